ctamp_module(NAME io SOURCES solution.cc results.cc robot_info.cc
  DEPS ctamp_search ctamp_robot ctamp_scene ctamp_symbolic ctamp_reasoner ctamp_kinmap ctamp_problem
       nlohmann_json::nlohmann_json)
