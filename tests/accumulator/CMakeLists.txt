if(TARGET es_accumulator)
  es_add_test(test_accumulator SOURCES test_settings.cpp test_accumulator.cpp test_frame_generator.cpp test_compare.cpp
    DEPS es_accumulator)
  es_add_test(test_accumulator_cli SOURCES test_cli.cpp DEPS es_accumulator)
  if(TARGET es-accumulate)
    add_dependencies(test_accumulator_cli es-accumulate)
  endif()
endif()
