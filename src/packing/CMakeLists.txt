opapack_module(packing
  SOURCES model.cpp state.cpp offsets.cpp heuristics.cpp candidates.cpp contours.cpp runner.cpp boxes.cpp metrics.cpp policy.cpp property_maps.cpp rules.cpp safety.cpp scene.cpp
  PUBLIC_DEPS opapack::catalog)
