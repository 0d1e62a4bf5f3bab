# The estimator is several files (front end, pre-integration, factors, marginalization,
# initialization, sliding window); every source under src/ belongs to the one library.
file(GLOB ES_VIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
es_add_library(es_vio SOURCES ${ES_VIO_SOURCES} DEPS es_io es_accumulator Ceres::ceres ${OpenCV_LIBS})
target_include_directories(es_vio PUBLIC ${OpenCV_INCLUDE_DIRS})
