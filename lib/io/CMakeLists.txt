# The ROS 1 bag storage library (Debian: librosbag-storage-dev). Its headers reach pluginlib and
# class_loader, which Debian installs one folder deeper, with their ROS 2 helpers beside them.
find_library(ROSBAG_STORAGE_LIBRARY rosbag_storage REQUIRED)
find_library(ROSTIME_LIBRARY rostime REQUIRED)
find_library(ROSCPP_SERIALIZATION_LIBRARY roscpp_serialization REQUIRED)
find_library(CPP_COMMON_LIBRARY cpp_common REQUIRED)
find_library(CONSOLE_BRIDGE_LIBRARY console_bridge REQUIRED)
find_package(Boost REQUIRED COMPONENTS filesystem)
# Debian's libzip CMake config wants the zip tools installed too: find the library itself.
find_library(ZIP_LIBRARY zip REQUIRED)
# ISA-L's igzip (Debian: libisal-dev) inflates deflated zip entries ~3x faster than zlib.
find_library(ISAL_LIBRARY isal REQUIRED)
add_library(es_rosbag_storage INTERFACE)
target_include_directories(es_rosbag_storage SYSTEM INTERFACE
  /usr/include/pluginlib /usr/include/class_loader /usr/include/rcpputils /usr/include/rcutils /usr/include/ament_index_cpp)
target_link_libraries(es_rosbag_storage INTERFACE ${ROSBAG_STORAGE_LIBRARY} ${ROSCPP_SERIALIZATION_LIBRARY}
  ${ROSTIME_LIBRARY} ${CPP_COMMON_LIBRARY} ${CONSOLE_BRIDGE_LIBRARY} Boost::filesystem)

es_add_library(es_io
  SOURCES src/yaml.cpp src/cache_bound.cpp src/catalog.cpp src/tum.cpp
          src/events_text.cpp src/byte_blocks.cpp src/event_cache.cpp src/sequence.cpp src/sequence_events.cpp
          src/sequence_writers.cpp src/events_memory.cpp src/sequence_sensor.cpp src/sequence_info.cpp
          src/dataset.cpp src/dataset_zip.cpp src/dataset_bag.cpp src/bag_records.cpp src/ros_messages.cpp src/convert_text.cpp
          src/convert_bag.cpp
  DEPS es_core yaml-cpp ${OpenCV_LIBS})
target_include_directories(es_io PUBLIC ${OpenCV_INCLUDE_DIRS})
find_package(Threads REQUIRED)
target_link_libraries(es_io PRIVATE es_rosbag_storage ${ZIP_LIBRARY} ${ISAL_LIBRARY} Threads::Threads)
