ctamp_module(NAME reasoner SOURCES reasoner.cc filter_report.cc
  DEPS ctamp_search ctamp_collision ctamp_kinmap ctamp_motion ctamp_constraints ctamp_filter
       ctamp_robot)
ctamp_test(reasoner_test DEPS ctamp_reasoner LABELS e2e)
ctamp_test(load_test DEPS ctamp_reasoner LABELS e2e)
