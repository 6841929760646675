ctamp_module(NAME collision SOURCES fcl_world.cc convex_hull.cc self_collision.cc
  DEPS ctamp_robot ctamp_scene fcl Qhull::qhull_r nlohmann_json::nlohmann_json)
ctamp_test(fcl_world_test DEPS ctamp_collision)
ctamp_test(convex_hull_test DEPS ctamp_collision)
ctamp_test(self_collision_test DEPS ctamp_collision)
ctamp_benchmark(collision_benchmark DEPS ctamp_collision)
