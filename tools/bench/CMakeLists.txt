# Throughput benchmarks: they print figures (events/s, MB/s, real-time factor); nothing is asserted.
# Installed with the tools. The diagnostic experiments live in research/.
macro(es_bench_if name lib)
  if(TARGET ${lib} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
    es_add_tool(${name} INSTALL SOURCES ${name}.cpp DEPS ${lib} ${ARGN})
  endif()
endmacro()

find_library(ES_BENCH_ZIP_LIBRARY zip REQUIRED)
es_bench_if(es-bench-io es_io ${ES_BENCH_ZIP_LIBRARY})
es_bench_if(es-bench-accumulator es_accumulator)
es_bench_if(es-bench-sim es_sim)
es_bench_if(es-bench-vio es_vio es_accumulator)
