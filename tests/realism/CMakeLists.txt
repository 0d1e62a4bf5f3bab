es_add_test(test_realism_unit SOURCES test_frame_statistics.cpp DEPS es_realism)
# Renders twin spans around the real windows of the shared data (skips without it): label `long`.
es_add_test(test_realism_shared SOURCES test_realism_report.cpp DEPS es_realism LABELS long)
target_compile_definitions(test_realism_shared PRIVATE ES_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
