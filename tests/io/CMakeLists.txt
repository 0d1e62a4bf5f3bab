es_add_test(test_io_catalog SOURCES test_catalog.cpp test_tum.cpp DEPS es_io)
es_add_test(test_io_sequence
  SOURCES test_events_text.cpp test_sequence.cpp test_event_cache.cpp test_sequence_info.cpp test_es_info.cpp
  DEPS es_io nlohmann_json::nlohmann_json)
if(TARGET es-info)
  add_dependencies(test_io_sequence es-info)
endif()
# The three forms of a sequence: bags are written at test time by Debian's python3-rosbag (with
# ES_SYSTEM_PYTHON, tests/CMakeLists.txt), zips by libzip.
find_library(ES_TEST_ZIP_LIBRARY zip REQUIRED)
es_add_test(test_io_formats SOURCES test_formats.cpp DEPS es_io es_sim ${ES_TEST_ZIP_LIBRARY})
target_compile_definitions(test_io_formats PRIVATE ES_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ES_MAKE_BAG="${CMAKE_CURRENT_SOURCE_DIR}/make_bag.py" ES_SYSTEM_PYTHON="${ES_SYSTEM_PYTHON}")
foreach(tool es-info es-convert)
  if(TARGET ${tool})
    add_dependencies(test_io_formats ${tool})
  endif()
endforeach()
add_test(NAME io_download_ecd COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_download_ecd.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(io_download_ecd PROPERTIES LABELS unit)
