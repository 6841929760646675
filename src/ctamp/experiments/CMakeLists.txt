ctamp_module(NAME experiments
  SOURCES generators.cc experiment.cc filter_scaling.cc shards.cc
  DEPS ctamp_reasoner ctamp_search ctamp_scene ctamp_symbolic ctamp_constraints ctamp_filter
       ctamp_common nlohmann_json::nlohmann_json fmt::fmt)
ctamp_test(generators_test DEPS ctamp_experiments)
ctamp_test(experiment_test DEPS ctamp_experiments LABELS e2e)
ctamp_test(filter_scaling_test DEPS ctamp_experiments)
ctamp_test(shards_test DEPS ctamp_experiments)
