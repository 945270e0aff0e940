# The robot cell: the depth camera and rendering, perception (regions, identification, pose
# estimation with Open3D, pick points), the simulated world (Bullet), the pipeline and cell runs.
opapack_module(cell
  SOURCES camera.cpp layout.cpp perception.cpp identification.cpp pose_estimation.cpp world.cpp pipeline.cpp cell_run.cpp frames.cpp
  PUBLIC_DEPS opapack::sim opapack::packing opapack::catalog opapack::geometry
  PRIVATE_DEPS Open3D::Open3D OpenMP::OpenMP_CXX fmt::fmt opencv_imgcodecs opencv_imgproc)
target_include_directories(opapack_cell SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
