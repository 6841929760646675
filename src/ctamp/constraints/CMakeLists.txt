ctamp_module(NAME constraints SOURCES network.cc build_network.cc dual_graph.cc
  DEPS ctamp_geometry ctamp_common ctamp_scene ctamp_symbolic ctamp_kinmap)
ctamp_test(network_test DEPS ctamp_constraints ctamp_filter)
ctamp_test(dual_graph_test DEPS ctamp_constraints)
