# Batch evaluation: grids, run keys, forked workers, shards, collection, tables, the paper
# reproduction and the regression gate, over the per-run pipeline (accumulate -> estimate ->
# evaluate, sim twins rendered on demand).
set(ES_SWEEP_SOURCES src/sha256.cpp src/content_hash.cpp src/grid.cpp src/plan.cpp src/run.cpp src/executor.cpp src/table.cpp
    src/results.cpp src/fake_run.cpp src/regression.cpp src/paper.cpp src/pipeline.cpp src/report.cpp src/twins.cpp
    src/statistics.cpp src/cells.cpp src/race.cpp)
set(ES_SWEEP_DEPS es_io es_accumulator es_vio es_eval es_sim nlohmann_json::nlohmann_json)
es_add_library(es_sweep SOURCES ${ES_SWEEP_SOURCES} DEPS ${ES_SWEEP_DEPS})

# The version shown includes PROJECT_VERSION and the checkout's git describe at configure time; the run
# key adds the hash of the running binary (content_hash.cpp), which a rebuild changes.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE ES_GIT_DESCRIBE
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
set(ES_SWEEP_VERSION "${PROJECT_VERSION}")
if(ES_GIT_DESCRIBE)
  string(APPEND ES_SWEEP_VERSION "-${ES_GIT_DESCRIBE}")
endif()
set_source_files_properties(src/plan.cpp PROPERTIES COMPILE_DEFINITIONS "ES_VERSION=\"${ES_SWEEP_VERSION}\"")
