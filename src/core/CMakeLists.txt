opapack_module(core
  SOURCES error.cpp distributed.cpp rng.cpp progress.cpp csv.cpp io.cpp parallel.cpp paths.cpp text.cpp ${OPAPACK_VERSION_CPP}
  PUBLIC_DEPS nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE_DEPS fmt::fmt)
add_dependencies(opapack_core opapack_version_info)
# Installed programs find share/opapack next to bin/; programs of other projects fall back to the
# configured prefix. No path of the source tree is compiled in.
include(GNUInstallDirs)
set_source_files_properties(paths.cpp PROPERTIES COMPILE_DEFINITIONS OPAPACK_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}")
