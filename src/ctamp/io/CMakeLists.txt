ctamp_module(NAME io SOURCES solution.cc results.cc plan_result.cc
  DEPS ctamp_search ctamp_robot ctamp_scene ctamp_symbolic ctamp_reasoner ctamp_kinmap ctamp_task
       nlohmann_json::nlohmann_json)
