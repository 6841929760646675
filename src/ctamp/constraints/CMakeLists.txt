ctamp_module(NAME constraints SOURCES network.cc DEPS ctamp_geometry ctamp_common)
