# es-fuzz: a seeded mutation fuzzer over the public parse functions, with a small committed corpus
# per parser. Label fuzz: a fixed number of inputs per target (CI runs them under ES_SANITIZE).
es_add_tool(es-fuzz SOURCES fuzz_parsers.cpp DEPS es_io es_accumulator es_vio es_sweep)
set(ES_FUZZ_INPUTS 3000 CACHE STRING "mutated inputs per fuzz target")
foreach(target events imu groundtruth calib tum images settings vio grid catalog bag zip)
  add_test(NAME fuzz_${target}
           COMMAND es-fuzz ${target} --corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target} --inputs ${ES_FUZZ_INPUTS})
  set_tests_properties(fuzz_${target} PROPERTIES LABELS fuzz TIMEOUT 600)
endforeach()
