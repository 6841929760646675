ctamp_module(NAME io SOURCES solution.cc results.cc
  DEPS ctamp_search ctamp_robot ctamp_scene ctamp_symbolic ctamp_reasoner ctamp_kinmap
       nlohmann_json::nlohmann_json)
