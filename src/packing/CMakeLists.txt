opapack_module(packing
  SOURCES model.cpp state.cpp offsets.cpp heuristics.cpp candidates.cpp runner.cpp boxes.cpp metrics.cpp policy.cpp property_maps.cpp rules.cpp safety.cpp scene.cpp
  PUBLIC_DEPS opapack::catalog
  PRIVATE_DEPS opencv_core opencv_imgproc)
target_include_directories(opapack_packing SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
