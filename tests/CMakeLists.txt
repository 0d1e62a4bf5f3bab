# One main() for every test binary: a private TMPDIR per test process (see common/test_main.cpp).
add_library(es_test_main STATIC common/test_main.cpp)
target_link_libraries(es_test_main PUBLIC GTest::gtest)

foreach(module core io accumulator eval sim realism vio sweep)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
