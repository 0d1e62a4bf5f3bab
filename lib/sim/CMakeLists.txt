es_add_library(es_sim
  SOURCES src/spline.cpp src/motion.cpp src/texture.cpp src/scene.cpp src/renderer.cpp src/event_simulator.cpp src/imu.cpp
          src/config.cpp src/simulate.cpp
  DEPS es_io ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
target_include_directories(es_sim PUBLIC ${OpenCV_INCLUDE_DIRS})
