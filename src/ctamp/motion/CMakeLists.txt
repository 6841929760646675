ctamp_module(NAME motion
  SOURCES path_planner.cc ompl_space.cc ompl_path_planner.cc smoothing.cc
  DEPS ctamp_common Eigen3::Eigen ctamp_ext_ompl fmt::fmt)
ctamp_test(path_planner_test DEPS ctamp_motion)
ctamp_test(smoothing_test DEPS ctamp_motion)
# The benchmark also plans in the shipped scenes with the FCL world (a benchmark-only link:
# the motion library itself knows only the CollisionChecker interface).
ctamp_benchmark(motion_benchmark DEPS ctamp_motion ctamp_collision)
