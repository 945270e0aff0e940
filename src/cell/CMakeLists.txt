# The robot cell's perception: the depth camera model and rendering, and pose estimation (Open3D).
opapack_module(cell
  SOURCES camera.cpp pose_estimation.cpp
  PUBLIC_DEPS opapack::geometry
  PRIVATE_DEPS Open3D::Open3D OpenMP::OpenMP_CXX fmt::fmt)
