# executor_test: built as C++17 to prove the header embeds in C++17 controllers
set(KME_LEGACY_DIR "${CMAKE_SOURCE_DIR}/../shared/legacy/kouretes" CACHE PATH
  "the original KME sample motions used as test inputs (tests skip when absent)")

add_executable(executor_test
  executor_test.cpp
  executor_load_test.cpp
  executor_alloc_test.cpp)
target_link_libraries(executor_test PRIVATE kme::executor GTest::gmock GTest::gtest_main)
set_target_properties(executor_test PROPERTIES
  CXX_STANDARD 17
  CXX_STANDARD_REQUIRED ON
  CXX_EXTENSIONS OFF)
target_compile_definitions(executor_test PRIVATE KME_LEGACY_DIR="${KME_LEGACY_DIR}")
gtest_discover_tests(executor_test)
