ctamp_module(NAME io SOURCES solution.cc
  DEPS ctamp_search ctamp_robot ctamp_scene ctamp_symbolic nlohmann_json::nlohmann_json)
