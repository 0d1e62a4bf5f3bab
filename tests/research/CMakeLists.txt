# The research probes' own numeric helpers (research/probes/*.hpp, header-only).
es_add_test(test_probe_helpers SOURCES test_probe_helpers.cpp DEPS Eigen3::Eigen)
target_include_directories(test_probe_helpers PRIVATE ${PROJECT_SOURCE_DIR}/research/probes)
