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

# The scripts' own helpers.
add_test(NAME research_screen_compare
         COMMAND ${ES_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/research/test_screen_compare.py)
set_tests_properties(research_screen_compare PROPERTIES LABELS unit)
add_test(NAME scripts_acceptance_report_draws
         COMMAND ${ES_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_acceptance_report_draws.py)
set_tests_properties(scripts_acceptance_report_draws PROPERTIES LABELS unit)
add_test(NAME scripts_report
         COMMAND ${ES_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_report.py)
set_tests_properties(scripts_report PROPERTIES LABELS unit)
add_test(NAME scripts_acceptance_report_vins_fusion
         COMMAND ${ES_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_acceptance_report_vins_fusion.py)
set_tests_properties(scripts_acceptance_report_vins_fusion PROPERTIES LABELS unit)
