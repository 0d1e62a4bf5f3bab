es_add_library(es_eval
  SOURCES src/association.cpp src/alignment.cpp src/metrics.cpp src/evaluate.cpp src/tables.cpp src/plot.cpp
  DEPS es_io nlohmann_json::nlohmann_json)
