es_add_library(es_accumulator
  SOURCES src/settings.cpp src/accumulator.cpp src/frame_generator.cpp src/compare.cpp src/frame_directory.cpp
  DEPS es_io ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
target_include_directories(es_accumulator PUBLIC ${OpenCV_INCLUDE_DIRS})
