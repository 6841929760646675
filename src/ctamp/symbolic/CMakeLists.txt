ctamp_module(NAME symbolic SOURCES sequence.cc DEPS ctamp_geometry ctamp_common ctamp_scene)
ctamp_test(sequence_test DEPS ctamp_symbolic)
