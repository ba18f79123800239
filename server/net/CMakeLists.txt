# kme_server_net: TCP sessions speaking the wire protocol (docs/protocol.md) over asio, and the
# kme-server program. One io_context thread serves every session; the control loop runs in its own.
find_package(Threads REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_path(KME_ASIO_INCLUDE_DIR asio.hpp)
if(NOT KME_ASIO_INCLUDE_DIR)
  message(FATAL_ERROR "server/net: standalone asio not found (Debian/Ubuntu: apt install libasio-dev)")
endif()

set(KME_SERVER_VERSION "${CMAKE_PROJECT_VERSION}")
if(NOT KME_SERVER_VERSION)
  set(KME_SERVER_VERSION "0.1.0")
endif()

add_library(kme_server_net STATIC
  src/server.cpp
  src/events.cpp
  src/commands_behaviour.cpp
  src/commands_fleet.cpp
  src/session.cpp
  src/limits.cpp
  src/heartbeat.cpp
  src/peer.cpp
  src/access.cpp
  src/commands.cpp
  src/commands_robot.cpp
  src/wire.cpp
)
add_library(kme::server_net ALIAS kme_server_net)
target_include_directories(kme_server_net PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(kme_server_net SYSTEM PRIVATE ${KME_ASIO_INCLUDE_DIR})
target_compile_definitions(kme_server_net PRIVATE ASIO_STANDALONE ASIO_NO_DEPRECATED
  KME_SERVER_VERSION="${KME_SERVER_VERSION}")
target_link_libraries(kme_server_net PUBLIC kme::runtime kme::protocol Threads::Threads)
target_compile_features(kme_server_net PUBLIC cxx_std_20)

add_executable(kme-server main.cpp)
target_link_libraries(kme-server PRIVATE kme::server_net kme::server_hardware CLI11::CLI11)
target_compile_definitions(kme-server PRIVATE KME_SERVER_VERSION="${KME_SERVER_VERSION}")
# --view, when server/viewer found GLFW (it defines KME_HAVE_VIEWER)
if(TARGET kme_server_viewer)
  target_link_libraries(kme-server PRIVATE kme::server_viewer)
endif()
# --dds, when server/dds found Cyclone DDS (it defines KME_HAVE_DDS)
if(TARGET kme_server_dds)
  target_link_libraries(kme-server PRIVATE kme::server_dds)
endif()
add_dependencies(kme-server kme_data)
install(TARGETS kme-server)

if(KME_BUILD_TESTS)
  file(GLOB KME_SERVER_NET_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*_test.cpp)
  add_executable(server_net_test ${KME_SERVER_NET_TESTS})
  target_link_libraries(server_net_test PRIVATE kme::testing kme::protocol kme::server_net GTest::gtest GTest::gtest_main)
  target_include_directories(server_net_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  add_dependencies(server_net_test kme-server)
  gtest_discover_tests(server_net_test DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 120 LABELS server)
endif()
