ctamp_module(NAME geometry SOURCES orientation.cc hybrid_pose.cc DEPS ctamp_common Eigen3::Eigen)
ctamp_test(geometry_test DEPS ctamp_geometry)
