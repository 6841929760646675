ctamp_module(NAME io SOURCES solution.cc results.cc plan_result.cc robot_info.cc
  DEPS ctamp_search ctamp_robot ctamp_scene ctamp_symbolic ctamp_reasoner ctamp_kinmap ctamp_task
       ctamp_problem ctamp_collision
       nlohmann_json::nlohmann_json)
