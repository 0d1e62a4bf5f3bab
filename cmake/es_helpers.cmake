# es_add_library(NAME SOURCES ... DEPS ...): a library under lib/<module>/ with public headers in include/.
function(es_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
endfunction()

# es_add_tool(NAME [INSTALL] SOURCES ... DEPS ...): an executable in build/bin/; INSTALL: also
# installed to <prefix>/bin by `cmake --install` (the tools and the throughput benches).
function(es_add_tool name)
  cmake_parse_arguments(ARG "INSTALL" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} CLI11::CLI11)
  if(ARG_INSTALL)
    install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endfunction()

# es_add_test(NAME SOURCES ... DEPS ... [LABELS ...] [TIMEOUT S]): a GoogleTest binary registered
# with CTest; TIMEOUT (seconds) bounds each of its test cases (default: none).
# Tests find sequences.yaml, configs/ and ../shared/ through the build tree's data directory, as the
# tools do (es::data_dir(): build/bin/../share/es); ES_BIN_DIR names the tools they run.
function(es_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} es_test_main)
  set(timeout)
  if(ARG_TIMEOUT)
    set(timeout TIMEOUT ${ARG_TIMEOUT})
  endif()
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    PROPERTIES LABELS "${labels}"
               ENVIRONMENT "ES_BIN_DIR=${CMAKE_BINARY_DIR}/bin"
               ${timeout}
    DISCOVERY_TIMEOUT 60)
endfunction()
