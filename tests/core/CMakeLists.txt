es_add_test(test_core SOURCES test_time.cpp test_text_file.cpp test_so3.cpp test_camera.cpp test_atomic_file.cpp DEPS es_core)
