opapack_module(core
  SOURCES error.cpp rng.cpp progress.cpp csv.cpp io.cpp parallel.cpp ${OPAPACK_VERSION_CPP}
  PUBLIC_DEPS nlohmann_json::nlohmann_json Threads::Threads)
add_dependencies(opapack_core opapack_version_info)
