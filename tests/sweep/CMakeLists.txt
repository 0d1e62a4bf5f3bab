es_add_test(test_sweep SOURCES test_sha256.cpp test_grid_plan.cpp test_run_keys.cpp test_executor.cpp test_regression.cpp test_report.cpp
            test_statistics.cpp test_draws.cpp
            test_sim_cache.cpp
            DEPS es_sweep)
# The real pipeline on short synthetic sequences: skipped (with the reason) until it is built.
es_add_test(test_e2e_sweep SOURCES test_e2e_sweep.cpp DEPS es_sweep LABELS e2e)
# The sweep page of configs/sweeps/small.yaml in a real headless browser (Debian's chromium, which
# scripts/install-deps.sh installs), label browser, in the default run: skipped with the reason when
# there is no browser. It runs the 12-run sweep (a few minutes on 2 cores the first time; its runs
# are kept in the user cache, so a rerun of the same code is quicker).
es_add_test(test_report_browser SOURCES test_report_browser.cpp DEPS es_sweep LABELS browser TIMEOUT 1200)
target_compile_definitions(test_report_browser PRIVATE ES_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET es-sweep)
  add_dependencies(test_report_browser es-sweep)
endif()
