cmake_minimum_required(VERSION 3.18)
project(es VERSION 0.1.0 LANGUAGES CXX)

# es: event-camera SLAM research toolchain. One library per concern, dependencies in one direction:
# core <- io <- accumulator, sim, eval <- vio <- sweep <- tools.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Bit-identical results across runs and machines of one kind: no -ffast-math, no -march=native.
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# ES_SANITIZE=ON: everything (libraries, tools, tests) with AddressSanitizer and
# UndefinedBehaviorSanitizer; any report aborts the process, so a test that triggers one fails.
# CI builds it in build-asan/ and runs the unit and e2e labels and the fuzz targets under it
# (scripts/sanitize.sh).
option(ES_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(ES_SANITIZE)
  # -O1 (after the build type's -O3, so it wins): the sanitizers' usual level, faster to compile.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -O1)
  add_link_options(-fsanitize=address,undefined)
  # Eigen stops trusting malloc's 16-byte alignment under ASan and pads its heap blocks itself; the
  # uninstrumented libceres.a does not, and the linker keeps one copy of each Eigen template for
  # both (SimplicialLDLT's AMD ordering: freed by the other scheme, an ASan heap-buffer-overflow in
  # sim::fit_smoothing_spline). glibc's and ASan's malloc do align to 16: one scheme everywhere.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs video calib3d features2d)
find_package(Ceres REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

option(ES_BUILD_TESTS "Build the GoogleTest suite" ON)
if(ES_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

include(cmake/es_helpers.cmake)
include(cmake/es_data_dir.cmake)

foreach(module core io accumulator eval sim realism vio sweep)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/lib/${module}/CMakeLists.txt)
    add_subdirectory(lib/${module})
  endif()
endforeach()
add_subdirectory(tools)
# The diagnostic experiments (research/README.md): built by default so that they keep compiling.
option(ES_BUILD_RESEARCH "Build the research probes" ON)
if(ES_BUILD_RESEARCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/research/CMakeLists.txt)
  add_subdirectory(research)
endif()
if(ES_BUILD_TESTS)
  add_subdirectory(tests)
  add_subdirectory(fuzz)
endif()
