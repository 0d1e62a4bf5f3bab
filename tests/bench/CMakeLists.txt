# The benchmark programs' own numeric helpers (tools/bench/*.hpp, header-only).
es_add_test(bench_test_helpers SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_helpers.cpp DEPS Eigen3::Eigen)
target_include_directories(bench_test_helpers PRIVATE ${PROJECT_SOURCE_DIR}/tools/bench)
