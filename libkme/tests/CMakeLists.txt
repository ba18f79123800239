file(GLOB KME_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(kme_core_test ${KME_CORE_TESTS})
target_link_libraries(kme_core_test PRIVATE kme::core kme::executor kme::testing GTest::gtest GTest::gmock GTest::gtest_main)
target_compile_definitions(kme_core_test PRIVATE
  KME_TESTDATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/testdata"
  KME_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
  KME_SOURCE_ROOT="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(kme_core_test DISCOVERY_TIMEOUT 30)
