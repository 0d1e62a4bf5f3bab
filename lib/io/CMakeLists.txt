es_add_library(es_io
  SOURCES src/yaml.cpp src/catalog.cpp src/tum.cpp
          src/events_text.cpp src/event_cache.cpp src/sequence.cpp src/sequence_events.cpp
          src/sequence_writers.cpp src/events_memory.cpp src/sequence_sensor.cpp src/sequence_info.cpp
  DEPS es_core yaml-cpp)
