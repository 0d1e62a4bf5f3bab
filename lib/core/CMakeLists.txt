es_add_library(es_core
  SOURCES src/time.cpp src/error.cpp src/text_file.cpp src/so3.cpp src/camera.cpp src/paths.cpp src/tool.cpp src/atomic_file.cpp src/python.cpp
  DEPS Eigen3::Eigen)
