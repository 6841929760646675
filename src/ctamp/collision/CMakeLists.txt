ctamp_module(NAME collision SOURCES fcl_world.cc DEPS ctamp_robot ctamp_scene fcl)
ctamp_test(fcl_world_test DEPS ctamp_collision)
ctamp_benchmark(collision_benchmark DEPS ctamp_collision)
