ctamp_module(NAME task SOURCES domain.cc goal.cc planner.cc loop.cc plan_problem.cc
  DEPS ctamp_reasoner ctamp_problem ctamp_pddl ctamp_symbolic ctamp_scene ctamp_constraints ctamp_filter
       yaml-cpp fmt::fmt)
ctamp_test(domain_test DEPS ctamp_task)
ctamp_test(goal_test DEPS ctamp_task)
ctamp_test(planner_test DEPS ctamp_task)
ctamp_test(loop_test DEPS ctamp_task LABELS e2e)
ctamp_test(plan_problem_test DEPS ctamp_task)
