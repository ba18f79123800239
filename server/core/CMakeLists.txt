# kme_server_core: the hardware interface and registry, the ideal backend, and the control loop.
# No sockets, no physics engine (the other backends are in server/hardware).
find_package(Threads REQUIRED)

add_library(kme_server_core STATIC
  src/hardware.cpp
  src/ideal_backend.cpp
  src/motion_plan.cpp
  src/control_loop.cpp
  src/loop_thread.cpp
  src/behaviour_host.cpp
)
add_library(kme::server_core ALIAS kme_server_core)
target_include_directories(kme_server_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kme_server_core PUBLIC kme::core Threads::Threads)
target_compile_features(kme_server_core PUBLIC cxx_std_20)
# a + (b - a) * u without fused multiply-add, bit for bit like libkme and the executor
target_compile_options(kme_server_core PRIVATE
  $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang,AppleClang>:-ffp-contract=off>)
set_target_properties(kme_server_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(KME_BUILD_TESTS)
  file(GLOB KME_SERVER_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*_test.cpp)
  if(NOT KME_WITH_MUJOCO)  # the sim backend's tests
    list(FILTER KME_SERVER_CORE_TESTS EXCLUDE REGEX "/sim_[a-z_]*_test\\.cpp$")
  endif()
  add_executable(server_core_test ${KME_SERVER_CORE_TESTS})
  # the loop is tested on the built-in backends (ideal; sim when built with MuJoCo)
  target_link_libraries(server_core_test PRIVATE kme::server_hardware kme::testing GTest::gtest GTest::gtest_main)
  target_compile_definitions(server_core_test PRIVATE KME_WITH_MUJOCO=$<BOOL:${KME_WITH_MUJOCO}>)
  # the tests see the private headers too (motion_plan.hpp)
  target_include_directories(server_core_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_definitions(server_core_test PRIVATE KME_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
  gtest_discover_tests(server_core_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS server)
endif()
