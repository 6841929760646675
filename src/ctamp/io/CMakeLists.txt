ctamp_module(NAME io SOURCES solution.cc plan_result.cc
  DEPS ctamp_search ctamp_robot ctamp_scene ctamp_symbolic ctamp_task nlohmann_json::nlohmann_json)
