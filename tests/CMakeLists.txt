find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
include(GoogleTest)

add_library(opapack_test_support STATIC support/test_support.cpp)
target_include_directories(opapack_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(opapack_test_support PUBLIC opapack::catalog GTest::gtest)
opapack_set_warnings(opapack_test_support)

set(OPAPACK_YCB_DIR "${PROJECT_SOURCE_DIR}/../shared/datasets/ycb" CACHE PATH "YCB meshes for the tests that need them")
# The CLI tests run the opapack command; without it (-DOPAPACK_BUILD_CLI=OFF) they are left out.
if(TARGET opapack)
  set(OPAPACK_BINARY_FILE "$<TARGET_FILE:opapack>")
else()
  set(OPAPACK_BINARY_FILE "")
endif()
target_compile_definitions(opapack_test_support PRIVATE OPAPACK_BINARY="${OPAPACK_BINARY_FILE}" OPAPACK_YCB_DIR="${OPAPACK_YCB_DIR}")

# One test program per module, tests/<module>/*.cpp.
function(opapack_test module)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  set(name test_${module})
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} opapack_test_support GTest::gtest_main rapidcheck_gtest rapidcheck)
  target_compile_definitions(${name} PRIVATE
    OPAPACK_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    OPAPACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    OPAPACK_YCB_DIR="${OPAPACK_YCB_DIR}"
    OPAPACK_BINARY="${OPAPACK_BINARY_FILE}")
  opapack_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

opapack_test(core LIBS opapack::core)
opapack_test(geometry LIBS opapack::geometry)
opapack_test(properties LIBS opapack::properties)
opapack_test(catalog LIBS opapack::catalog)
# The packing tests compare the border follower with OpenCV's findContours.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
opapack_test(packing LIBS opapack::packing opencv_imgproc)
target_include_directories(test_packing SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
opapack_test(sim LIBS opapack::sim)
# One sim test reads Bullet's process-wide sleep time, which opapack must leave alone.
target_include_directories(test_sim SYSTEM PRIVATE ${BULLET_DYNAMICS_INCLUDE_DIR})
target_compile_definitions(test_sim PRIVATE BT_USE_DOUBLE_PRECISION)
find_library(HTTPLIB_LIBRARY cpp-httplib REQUIRED)
find_package(OpenSSL REQUIRED)
opapack_test(recognition LIBS opapack::recognition opapack::core opapack::catalog ${HTTPLIB_LIBRARY} OpenSSL::SSL OpenSSL::Crypto)
# The distributed evaluation tests join jobs with the learning module's join_job.
opapack_test(eval LIBS opapack::eval opapack::learning)
# The viz tests read screenshots and renderings with OpenCV and glTF files with tinygltf's reader.
find_package(TinyGLTF REQUIRED)
opapack_test(viz LIBS opapack::viz opencv_imgcodecs opencv_imgproc TinyGLTF::TinyGLTF)
if(TARGET opapack)
  opapack_test(cli LIBS opapack::eval)
  add_dependencies(test_cli opapack)
endif()
opapack_test(cell LIBS opapack::cell opapack::catalog opapack::geometry)
# The service tests talk HTTP to it with cpp-httplib's client.
opapack_test(service LIBS opapack::service opapack::eval opapack::geometry ${HTTPLIB_LIBRARY} OpenSSL::SSL OpenSSL::Crypto)
if(TARGET opapack)
  add_dependencies(test_service opapack)  # ServeCommand runs the command
endif()
# The learning tests reach OPA-Net through the module's internal headers.
opapack_test(learning LIBS opapack::learning opapack::sim opapack::catalog)
find_package(Torch REQUIRED)
target_include_directories(test_learning SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
target_include_directories(test_learning PRIVATE ${PROJECT_SOURCE_DIR}/src/learning)
target_link_libraries(test_learning PRIVATE ${TORCH_LIBRARIES})
# Installing and building a project against the installed package (cmake --install, find_package).
if(OPAPACK_INSTALL AND TARGET opapack)
  add_test(NAME Install.ConsumerBuildsWithFindPackageAndTheInstalledCliPacks
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_and_consume.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(Install.ConsumerBuildsWithFindPackageAndTheInstalledCliPacks PROPERTIES TIMEOUT 900)
endif()
add_test(NAME Install.EveryOptionCombinationConfigures
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/configure_every_combination.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(Install.EveryOptionCombinationConfigures PROPERTIES TIMEOUT 600)
add_test(NAME Install.EmbedsWithAddSubdirectory
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/embed_with_add_subdirectory.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(Install.EmbedsWithAddSubdirectory PROPERTIES TIMEOUT 900)
# The Python suite (tests/python, pytest): the module in <build>/python and the opapack command,
# one test per file so that ctest runs them side by side.
if(TARGET opapack_python)
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(file IN LISTS python_tests)
    get_filename_component(stem ${file} NAME_WE)
    add_test(NAME Python.${stem} COMMAND ${OPAPACK_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file})
    set_tests_properties(Python.${stem} PROPERTIES TIMEOUT 900
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;OPAPACK_BIN=${OPAPACK_BINARY_FILE};PYTHONDONTWRITEBYTECODE=1")
  endforeach()
  add_test(NAME Python.PipInstallWorksOffline COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/pip_install.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(Python.PipInstallWorksOffline PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
endif()
