# Batch evaluation: grids, run keys, forked workers, shards, collection, tables, the paper
# reproduction and the regression gate. The real per-run pipeline (accumulate -> estimate ->
# evaluate) is compiled in once the libraries it needs exist; without them es-sweep still plans,
# runs the fake runner, shards and collects, and a real run fails with a reason saying so.
set(ES_SWEEP_SOURCES src/sha256.cpp src/grid.cpp src/plan.cpp src/run.cpp src/executor.cpp src/table.cpp
    src/results.cpp src/fake_run.cpp src/regression.cpp src/paper.cpp src/pipeline.cpp)
set(ES_SWEEP_DEPS es_io nlohmann_json::nlohmann_json)
# The estimator is written while this is: its library exists before run_vio is defined, so the
# pipeline is compiled in once a source of lib/vio defines it.
set(ES_SWEEP_HAS_PIPELINE 0)
set(ES_SWEEP_HAS_SIM 0)
file(GLOB ES_SWEEP_VIO_SOURCES ${PROJECT_SOURCE_DIR}/lib/vio/src/*.cpp)
set(ES_SWEEP_RUN_VIO_DEFINED FALSE)
foreach(src ${ES_SWEEP_VIO_SOURCES})
  file(STRINGS ${src} defines_run_vio REGEX "^VioRunResult run_vio\\(")
  if(defines_run_vio)
    set(ES_SWEEP_RUN_VIO_DEFINED TRUE)
  endif()
endforeach()
if(TARGET es_vio AND TARGET es_accumulator AND TARGET es_eval AND ES_SWEEP_RUN_VIO_DEFINED)
  list(APPEND ES_SWEEP_DEPS es_vio es_accumulator es_eval)
  set(ES_SWEEP_HAS_PIPELINE 1)
endif()
if(TARGET es_sim AND EXISTS ${PROJECT_SOURCE_DIR}/lib/sim/include/es/sim/simulate.hpp)
  list(APPEND ES_SWEEP_DEPS es_sim)
  set(ES_SWEEP_HAS_SIM 1)
endif()
message(STATUS "es_sweep: pipeline ${ES_SWEEP_HAS_PIPELINE}, sim twins ${ES_SWEEP_HAS_SIM}")
es_add_library(es_sweep SOURCES ${ES_SWEEP_SOURCES} DEPS ${ES_SWEEP_DEPS})

# The run key includes the version: PROJECT_VERSION and the checkout's git describe at configure time.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE ES_GIT_DESCRIBE
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
set(ES_SWEEP_VERSION "${PROJECT_VERSION}")
if(ES_GIT_DESCRIBE)
  string(APPEND ES_SWEEP_VERSION "-${ES_GIT_DESCRIBE}")
endif()
set_source_files_properties(src/plan.cpp PROPERTIES COMPILE_DEFINITIONS "ES_VERSION=\"${ES_SWEEP_VERSION}\"")
target_compile_definitions(es_sweep PRIVATE ES_SWEEP_HAS_PIPELINE=${ES_SWEEP_HAS_PIPELINE}
                                                   ES_SWEEP_HAS_SIM=${ES_SWEEP_HAS_SIM})
