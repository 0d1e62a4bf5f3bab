es_add_library(es_accumulator
  SOURCES src/settings.cpp src/accumulator.cpp src/frame_generator.cpp src/compare.cpp
  DEPS es_io ${OpenCV_LIBS})
target_include_directories(es_accumulator PUBLIC ${OpenCV_INCLUDE_DIRS})
