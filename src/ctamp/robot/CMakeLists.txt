ctamp_module(NAME robot
  SOURCES arm.cc robot_model.cc mesh.cc srs_ik.cc ur_ik.cc numeric_ik.cc semi_analytic_ik.cc
    reference_ik.cc ik.cc
  DEPS ctamp_common ctamp_geometry Eigen3::Eigen ctamp_ext_urdfdom yaml-cpp assimp::assimp
       tinyxml2::tinyxml2)
ctamp_test(robot_model_test DEPS ctamp_robot)
ctamp_test(mesh_test DEPS ctamp_robot)
ctamp_test(srs_ik_test DEPS ctamp_robot)
ctamp_test(ur_ik_test DEPS ctamp_robot)
ctamp_test(numeric_ik_test DEPS ctamp_robot)
ctamp_test(semi_analytic_ik_test DEPS ctamp_robot)
ctamp_test(ik_test DEPS ctamp_robot)
ctamp_benchmark(ik_benchmark DEPS ctamp_robot)
