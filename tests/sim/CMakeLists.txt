es_add_test(test_sim_unit
  SOURCES test_spline.cpp test_motion.cpp test_event_simulator.cpp test_render.cpp test_texture.cpp test_imu.cpp
          test_scene.cpp test_shapes.cpp test_boxes_scene.cpp
  DEPS es_sim)
es_add_test(test_sim_sequence SOURCES test_sequence.cpp DEPS es_sim)
es_add_test(test_sim_long SOURCES test_long.cpp DEPS es_sim LABELS long)
foreach(t test_sim_sequence test_sim_long)
  target_compile_definitions(${t} PRIVATE ES_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
