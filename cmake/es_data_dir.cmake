# The data directory es finds at run time (es::data_dir(), lib/core/include/es/core/paths.hpp):
# $ES_DATA_DIR, else <directory of the executable>/../share/es. No path into the source tree is
# compiled into a binary; instead the build tree gets build/share/es at configure time, whose
# entries are links to the source tree's sequences.yaml, configs/ and python/ (edits show at once,
# no copy to keep in step), and a link `shared` to the source tree's ../shared (the ECD data, when
# it is there). `cmake --install` copies the same entries under <prefix>/share/es and the tools
# under <prefix>/bin; an installed es finds the ECD data through $ES_SHARED_DIR or
# <prefix>/share/es/shared.
set(ES_BUILD_DATA_DIR ${CMAKE_BINARY_DIR}/share/es)
file(MAKE_DIRECTORY ${ES_BUILD_DATA_DIR})
foreach(entry sequences.yaml configs python)
  file(REMOVE ${ES_BUILD_DATA_DIR}/${entry})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${entry} ${ES_BUILD_DATA_DIR}/${entry} SYMBOLIC)
endforeach()
get_filename_component(ES_SOURCE_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)
file(REMOVE ${ES_BUILD_DATA_DIR}/shared)
file(CREATE_LINK ${ES_SOURCE_SHARED_DIR} ${ES_BUILD_DATA_DIR}/shared SYMBOLIC)

include(GNUInstallDirs)
set(ES_INSTALL_DATA_DIR ${CMAKE_INSTALL_DATADIR}/es)
install(FILES ${PROJECT_SOURCE_DIR}/sequences.yaml DESTINATION ${ES_INSTALL_DATA_DIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs ${PROJECT_SOURCE_DIR}/python DESTINATION ${ES_INSTALL_DATA_DIR}
        PATTERN "__pycache__" EXCLUDE)
