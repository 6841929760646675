ctamp_module(NAME pddl SOURCES sexpr.cc pddl.cc ground.cc DEPS ctamp_common)
ctamp_test(sexpr_test DEPS ctamp_pddl)
ctamp_test(pddl_test DEPS ctamp_pddl)
ctamp_test(ground_test DEPS ctamp_pddl)
