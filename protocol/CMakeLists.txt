# the wire protocol (docs/protocol.md): framing, parsing, formatting; no sockets
add_library(kme_protocol STATIC src/protocol.cpp)
add_library(kme::protocol ALIAS kme_protocol)
target_include_directories(kme_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kme_protocol PUBLIC kme::core)

if(KME_BUILD_TESTS)
  add_executable(protocol_test tests/protocol_test.cpp)
  target_link_libraries(protocol_test PRIVATE kme::protocol GTest::gmock GTest::gtest_main)
  gtest_discover_tests(protocol_test)
endif()
