# runtime/ - what plays a motion on a robot, below the network: the hardware interface and its
# registry, the ideal backend, the control loop (kme_runtime: no sockets, no physics engine), and
# the sim backend on MuJoCo (sim/, kme_runtime_sim, with KME_WITH_MUJOCO). kme-server, the physics
# check (analysis/) and the benchmarks play on it; the real-hardware backends are in server/hardware.
find_package(Threads REQUIRED)

add_library(kme_runtime STATIC
  src/hardware.cpp
  src/ideal_backend.cpp
  src/motion_plan.cpp
  src/control_loop.cpp
  src/loop_thread.cpp
  src/behaviour_host.cpp
)
add_library(kme::runtime ALIAS kme_runtime)
target_include_directories(kme_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kme_runtime PUBLIC kme::core Threads::Threads)
target_compile_features(kme_runtime PUBLIC cxx_std_20)
# a + (b - a) * u without fused multiply-add, bit for bit like libkme and the executor
target_compile_options(kme_runtime PRIVATE
  $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang,AppleClang>:-ffp-contract=off>)
set_target_properties(kme_runtime PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(KME_WITH_MUJOCO)
  add_subdirectory(sim)  # the sim backend: the robot's MuJoCo model
endif()

if(KME_BUILD_TESTS)
  file(GLOB KME_RUNTIME_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*_test.cpp)
  if(NOT KME_WITH_MUJOCO)  # the sim backend's tests
    list(FILTER KME_RUNTIME_TESTS EXCLUDE REGEX "/sim_[a-z_]*_test\\.cpp$")
  endif()
  add_executable(runtime_test ${KME_RUNTIME_TESTS})
  # the loop is tested on the runtime's own backends (ideal; sim when built with MuJoCo)
  target_link_libraries(runtime_test PRIVATE kme::runtime kme::testing GTest::gtest GTest::gtest_main)
  if(KME_WITH_MUJOCO)
    target_link_libraries(runtime_test PRIVATE kme::runtime_sim)
  endif()
  target_compile_definitions(runtime_test PRIVATE KME_WITH_MUJOCO=$<BOOL:${KME_WITH_MUJOCO}>)
  # the tests see the private headers too (motion_plan.hpp)
  target_include_directories(runtime_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_definitions(runtime_test PRIVATE KME_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
  gtest_discover_tests(runtime_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS runtime)
endif()
