es_add_library(es_io
  SOURCES src/yaml.cpp src/catalog.cpp src/tum.cpp
  DEPS es_core yaml-cpp)
