es_add_library(es_realism
  SOURCES src/frame_statistics.cpp src/realism.cpp
  DEPS es_sim es_accumulator es_io ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
target_include_directories(es_realism PUBLIC ${OpenCV_INCLUDE_DIRS})
