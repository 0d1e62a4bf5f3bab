# Diagnostic experiments (research/README.md): programs that measure one question about the
# pipeline against a twin's truth and print what they find; nothing is asserted and nothing is
# installed. Built by default (and so in CI) so that they keep compiling with the libraries.
macro(es_probe_if name lib)
  if(TARGET ${lib} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/probes/${name}.cpp)
    es_add_tool(${name} SOURCES probes/${name}.cpp DEPS ${lib} ${ARGN})
  endif()
endmacro()

es_probe_if(es-probe-vio-init es_vio es_accumulator)
es_probe_if(es-probe-person es_vio es_sim es_accumulator)
es_probe_if(es-probe-track es_vio es_realism es_accumulator)
