es_add_test(test_sweep SOURCES test_sha256.cpp test_grid_plan.cpp test_run_keys.cpp test_executor.cpp test_regression.cpp test_report.cpp
            test_statistics.cpp test_draws.cpp
            test_sim_cache.cpp
            DEPS es_sweep)
# The real pipeline on short synthetic sequences: skipped (with the reason) until it is built.
es_add_test(test_e2e_sweep SOURCES test_e2e_sweep.cpp DEPS es_sweep LABELS e2e)
# The sweep page of configs/sweeps/small.yaml in a real headless browser (Debian's chromium;
# scripts/install-deps.sh --browser), label browser: skipped with the reason when there is none,
# so the core suite never needs one. It runs the 12-run sweep (2-3 minutes on 2 cores the first
# time; its runs are kept in the user cache, so a rerun of the same code takes ~20 s).
es_add_test(test_report_browser SOURCES test_report_browser.cpp DEPS es_sweep LABELS browser)
if(TARGET es-sweep)
  add_dependencies(test_report_browser es-sweep)
endif()
