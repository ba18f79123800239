# executor_test: built as C++17 to prove the header embeds in C++17 controllers

add_executable(executor_test
  executor_test.cpp
  executor_load_test.cpp
  executor_refuse_test.cpp
  executor_alloc_test.cpp
  behaviour_test.cpp
  kernel_copy_test.cpp)
target_link_libraries(executor_test PRIVATE kme::executor kme::testing GTest::gmock GTest::gtest_main)
set_target_properties(executor_test PROPERTIES
  CXX_STANDARD 17
  CXX_STANDARD_REQUIRED ON
  CXX_EXTENSIONS OFF)
target_compile_definitions(executor_test PRIVATE KME_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# the counting operator new/delete of the allocation test are malloc/free by design; GCC 12 takes
# the inlined vector frees for mismatches
set_source_files_properties(executor_alloc_test.cpp PROPERTIES COMPILE_OPTIONS
  "$<$<CXX_COMPILER_ID:GNU>:-Wno-mismatched-new-delete>")
gtest_discover_tests(executor_test)
