# One main() for every test binary: a private TMPDIR per test process (see common/test_main.cpp).
add_library(es_test_main STATIC common/test_main.cpp)
target_link_libraries(es_test_main PUBLIC GTest::gtest)

# The system python3 (where Debian's python3-rosbag lives): tests/io writes bags with it, and the
# scripts' own helpers run their unittest under it.
find_program(ES_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)

foreach(module core io accumulator eval sim realism vio sweep research install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# Every executable of tools/, tools/bench/ and research/ exits 2 on a bad flag (one CLI convention).
get_property(es_tools DIRECTORY ${PROJECT_SOURCE_DIR}/tools PROPERTY BUILDSYSTEM_TARGETS)
get_property(es_benches DIRECTORY ${PROJECT_SOURCE_DIR}/tools/bench PROPERTY BUILDSYSTEM_TARGETS)
set(es_probes)
if(TARGET es-probe-person)
  get_property(es_probes DIRECTORY ${PROJECT_SOURCE_DIR}/research PROPERTY BUILDSYSTEM_TARGETS)
endif()
add_test(NAME cli_bad_flags_exit_2
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_flags.sh ${CMAKE_BINARY_DIR}/bin ${es_tools} ${es_benches} ${es_probes})
set_tests_properties(cli_bad_flags_exit_2 PROPERTIES LABELS unit)

# The scripts' own helpers: each test script runs under the system python, label unit.
function(es_add_python_test name script)
  add_test(NAME ${name} COMMAND ${ES_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${script})
  set_tests_properties(${name} PROPERTIES LABELS unit)
endfunction()
es_add_python_test(research_screen_compare research/test_screen_compare.py)
es_add_python_test(research_vio_screen research/test_vio_screen.py)
es_add_python_test(scripts_acceptance_report_draws scripts/test_acceptance_report_draws.py)
es_add_python_test(scripts_report scripts/test_report.py)
es_add_python_test(scripts_acceptance_report_vins_fusion scripts/test_acceptance_report_vins_fusion.py)
es_add_python_test(scripts_sweep_cells scripts/test_sweep_cells.py)
