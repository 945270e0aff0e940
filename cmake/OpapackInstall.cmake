# Install rules: the module libraries with their public headers, an exported opapack::opapack
# target that links them all, a package config with its version file, the CLI, and the models
# and data that installed programs find under share/opapack (core/paths.hpp).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(OPAPACK_MODULES core geometry properties catalog packing sim recognition learning viz eval cell service)
set(opapack_targets)
foreach(module IN LISTS OPAPACK_MODULES)
  list(APPEND opapack_targets opapack_${module})
  target_include_directories(opapack_${module} PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(opapack_${module} PROPERTIES EXPORT_NAME ${module})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/${module}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()

# One target for consumers: opapack::opapack is every module.
add_library(opapack_all INTERFACE)
set_target_properties(opapack_all PROPERTIES EXPORT_NAME opapack)
target_link_libraries(opapack_all INTERFACE ${opapack_targets})
add_library(opapack::opapack ALIAS opapack_all)

install(TARGETS ${opapack_targets} opapack_all EXPORT opapackTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(OPAPACK_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/opapack)
install(EXPORT opapackTargets NAMESPACE opapack:: DESTINATION ${OPAPACK_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/opapackConfig.cmake.in
  ${PROJECT_BINARY_DIR}/opapackConfig.cmake INSTALL_DESTINATION ${OPAPACK_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/opapackConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/opapackConfig.cmake ${PROJECT_BINARY_DIR}/opapackConfigVersion.cmake
  DESTINATION ${OPAPACK_CMAKE_DIR})

if(TARGET opapack)
  install(TARGETS opapack RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
# The shipped models (model.pt, train.json; not the training curves) and the data files.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/opapack/models
  FILES_MATCHING PATTERN "model.pt" PATTERN "train.json")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/opapack/data)
