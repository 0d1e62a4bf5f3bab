es_add_test(test_io_catalog SOURCES test_catalog.cpp test_tum.cpp DEPS es_io)
es_add_test(test_io_sequence SOURCES test_events_text.cpp test_sequence.cpp DEPS es_io)
