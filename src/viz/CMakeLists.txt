# The viewer page embeds three.js, bundled from npm (src/viz/web/package-lock.json) when opapack
# is built: the page needs no network when it is opened.
# -DOPAPACK_BUILD_VIEWER=OFF leaves the page out (no npm needed); viz::viewer_available() says which.
set(viewer_sources "")
if(OPAPACK_BUILD_VIEWER)
  find_program(NPM_PROGRAM npm)
  if(NOT NPM_PROGRAM)
    message(FATAL_ERROR "npm not found: the viewer bundles three.js from npm at build time (scripts/install_deps.sh installs nodejs and npm)")
  endif()
  set(web_source ${CMAKE_CURRENT_SOURCE_DIR}/web)
  set(web_build ${CMAKE_CURRENT_BINARY_DIR}/web)
  add_custom_command(
    OUTPUT ${web_build}/node_modules/.package-lock.json
    COMMAND ${CMAKE_COMMAND} -E make_directory ${web_build}
    COMMAND ${CMAKE_COMMAND} -E copy ${web_source}/package.json ${web_source}/package-lock.json ${web_build}
    COMMAND ${NPM_PROGRAM} ci --no-audit --no-fund --loglevel=error
    WORKING_DIRECTORY ${web_build}
    DEPENDS ${web_source}/package.json ${web_source}/package-lock.json
    COMMENT "npm ci: three.js and esbuild for the viewer"
    VERBATIM)
  add_custom_command(
    OUTPUT ${web_build}/viewer.bundle.js
    COMMAND ${CMAKE_COMMAND} -E copy ${web_source}/viewer.js ${web_build}/viewer.js
    COMMAND ${web_build}/node_modules/.bin/esbuild viewer.js --bundle --minify --format=iife --target=es2020
            --legal-comments=eof --log-level=warning --outfile=viewer.bundle.js
    WORKING_DIRECTORY ${web_build}
    DEPENDS ${web_source}/viewer.js ${web_build}/node_modules/.package-lock.json
    COMMENT "esbuild: bundling the viewer with three.js"
    VERBATIM)
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp
    COMMAND ${CMAKE_COMMAND} -DTEMPLATE=${web_source}/viewer.html -DBUNDLE=${web_build}/viewer.bundle.js
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp -P ${PROJECT_SOURCE_DIR}/cmake/EmbedViewer.cmake
    DEPENDS ${web_source}/viewer.html ${web_build}/viewer.bundle.js ${PROJECT_SOURCE_DIR}/cmake/EmbedViewer.cmake
    VERBATIM)
  set(viewer_sources ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp)
endif()

# glTF export with tinygltf; offscreen rendering with Mesa's OSMesa, written as PNG by OpenCV.
find_package(TinyGLTF REQUIRED)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
find_library(OSMESA_LIBRARY OSMesa REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
# Plots are drawn once, as SVG; librsvg rasterises them to PNG.
find_package(PkgConfig REQUIRED)
pkg_check_modules(RSVG REQUIRED IMPORTED_TARGET librsvg-2.0 cairo)
opapack_module(viz
  SOURCES svg_plot.cpp svg_raster.cpp scene.cpp viewer.cpp gltf.cpp render.cpp ${viewer_sources}
  PUBLIC_DEPS opapack::packing
  PRIVATE_DEPS fmt::fmt TinyGLTF::TinyGLTF ${OSMESA_LIBRARY} opencv_imgcodecs opencv_imgproc PkgConfig::RSVG)
target_include_directories(opapack_viz SYSTEM PRIVATE ${OSMESA_INCLUDE_DIR})
target_compile_definitions(opapack_viz PRIVATE OPAPACK_HAVE_VIEWER=$<BOOL:${OPAPACK_BUILD_VIEWER}>)
