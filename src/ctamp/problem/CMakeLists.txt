ctamp_module(NAME problem SOURCES problem.cc
  DEPS ctamp_common ctamp_robot ctamp_scene ctamp_symbolic)
ctamp_test(problem_test DEPS ctamp_problem)
