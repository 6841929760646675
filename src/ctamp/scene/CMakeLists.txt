ctamp_module(NAME scene SOURCES scene.cc grasp.cc DEPS ctamp_geometry yaml-cpp)
ctamp_test(scene_test DEPS ctamp_scene)
ctamp_test(grasp_test DEPS ctamp_scene)
