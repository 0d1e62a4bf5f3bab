es_add_test(test_io_catalog SOURCES test_catalog.cpp test_tum.cpp DEPS es_io)
es_add_test(test_io_sequence
  SOURCES test_events_text.cpp test_sequence.cpp test_event_cache.cpp test_sequence_info.cpp test_es_info.cpp
  DEPS es_io nlohmann_json::nlohmann_json)
if(TARGET es-info)
  add_dependencies(test_io_sequence es-info)
endif()
