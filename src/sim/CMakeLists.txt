# Bullet in double precision (the -float64 build of libbullet-dev), linked privately: no Bullet
# header leaves this module.
opapack_module(sim SOURCES bullet_simulator.cpp PUBLIC_DEPS opapack::packing
  PRIVATE_DEPS BulletDynamics-float64 BulletCollision-float64 LinearMath-float64)
target_include_directories(opapack_sim SYSTEM PRIVATE ${BULLET_DYNAMICS_INCLUDE_DIR})
target_compile_definitions(opapack_sim PRIVATE BT_USE_DOUBLE_PRECISION)
