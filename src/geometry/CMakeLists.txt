opapack_module(geometry
  SOURCES mesh.cpp mesh_io.cpp validation.cpp mass.cpp hull.cpp stable_poses.cpp raster.cpp
          orientations.cpp sampling.cpp distance.cpp self_intersection.cpp
  PUBLIC_DEPS opapack::core Eigen3::Eigen
  PRIVATE_DEPS assimp::assimp Qhull::qhull_r fcl fmt::fmt)
