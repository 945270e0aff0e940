# Warnings apply to opapack's own targets only (never to dependants or third-party headers).
function(opapack_set_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual -Wnull-dereference
    -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
  if(OPAPACK_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12's instrumentation makes -Wmaybe-uninitialized fire inside libstdc++ (std::regex,
    # std::function): false positives that the uninstrumented build does not give.
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
  if(OPAPACK_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  # __FILE__ in opapack's and its dependencies' macros names files relative to the source tree,
  # so no path of the build machine ends up in the binaries.
  target_compile_options(${target} PRIVATE -fmacro-prefix-map=${PROJECT_SOURCE_DIR}/=)
endfunction()

# A library module: sources in src/<name>, public headers in src/<name>/include/opapack/<name>.
function(opapack_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(opapack_${name} ${ARG_SOURCES})
  add_library(opapack::${name} ALIAS opapack_${name})
  target_include_directories(opapack_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(opapack_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  opapack_set_warnings(opapack_${name})
endfunction()
