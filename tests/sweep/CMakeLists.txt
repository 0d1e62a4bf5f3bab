es_add_test(test_sweep SOURCES test_sha256.cpp test_grid_plan.cpp test_run_keys.cpp test_executor.cpp test_regression.cpp DEPS es_sweep)
# The real pipeline on short synthetic sequences: skipped (with the reason) until it is built.
es_add_test(test_e2e_sweep SOURCES test_e2e_sweep.cpp DEPS es_sweep LABELS e2e)
