ctamp_module(NAME filter SOURCES lp_solver.cc filter.cc export_lp.cc
  DEPS ctamp_constraints ctamp_geometry ctamp_common PkgConfig::CLP fmt::fmt Eigen3::Eigen)
ctamp_test(lp_solver_test DEPS ctamp_filter)
ctamp_test(filter_test DEPS ctamp_filter)
ctamp_test(export_lp_test DEPS ctamp_filter)
ctamp_benchmark(filter_benchmark DEPS ctamp_filter ctamp_constraints)
