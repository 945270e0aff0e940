# The only module that includes LibTorch; its public headers do not, so dependants compile
# without torch headers.
find_package(Torch REQUIRED)
# c10d logs through glog (a dependency of libtorch-dev); distributed.cpp sets its level.
find_package(glog REQUIRED)
opapack_module(learning
  SOURCES config.cpp environment.cpp observation.cpp reward.cpp replay.cpp opa_net.cpp model_metadata.cpp model_file.cpp policy.cpp threads.cpp trainer.cpp
          training_log.cpp distributed.cpp
  PUBLIC_DEPS opapack::packing opapack::sim
  PRIVATE_DEPS ${TORCH_LIBRARIES} glog::glog fmt::fmt)
# Torch's headers are third-party: no project warnings from them.
target_include_directories(opapack_learning SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
# c10d's Gloo process group is declared only with USE_C10D_GLOO (Debian's LibTorch is built with
# it; its headers include Gloo's, from libgloo-dev).
set_source_files_properties(distributed.cpp PROPERTIES COMPILE_DEFINITIONS USE_C10D_GLOO)
