es_add_test(test_io_catalog SOURCES test_catalog.cpp test_tum.cpp DEPS es_io)
