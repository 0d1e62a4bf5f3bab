# One small executable per task; each is a thin layer of CLI11 flags over the libraries.
# A tool is built when its library is there, so the tree builds at every stage.
macro(es_tool_if name lib)
  if(TARGET ${lib} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
    es_add_tool(${name} INSTALL SOURCES ${name}.cpp DEPS ${lib} ${ARGN})
  endif()
endmacro()

es_tool_if(es-info es_io)
es_tool_if(es-convert es_io)
# es-eval --paper runs the pipeline through the sweep library's cached machinery.
es_tool_if(es-eval es_eval es_sweep)
es_tool_if(es-accumulate es_accumulator)
es_tool_if(es-sim es_sim)
es_tool_if(es-realism es_realism)
es_tool_if(es-vio es_vio es_accumulator es_eval)
es_tool_if(es-sweep es_sweep)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
