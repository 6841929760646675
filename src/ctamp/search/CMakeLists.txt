ctamp_module(NAME search
  SOURCES sampling.cc instances.cc placements.cc search.cc
  DEPS ctamp_common ctamp_geometry ctamp_scene ctamp_symbolic ctamp_constraints ctamp_filter
       ctamp_kinmap ctamp_motion ctamp_robot Eigen3::Eigen fmt::fmt)
ctamp_test(sampling_test DEPS ctamp_search)
ctamp_test(instances_test DEPS ctamp_search)
ctamp_test(search_test DEPS ctamp_search)
ctamp_test(depth_set_test DEPS ctamp_search)
ctamp_test(placements_test DEPS ctamp_search)
