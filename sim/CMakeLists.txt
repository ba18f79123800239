# sim/ - kme_sim: MuJoCo physics of the robot a description names (the bundled Nao by default);
# joints, rest pose, shared motors and feet come from the description through the body layer.
add_library(kme_sim STATIC src/mujoco_sim.cpp)
add_library(kme::sim ALIAS kme_sim)
target_include_directories(kme_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(kme_sim PUBLIC cxx_std_20)
target_link_libraries(kme_sim PUBLIC kme::body kme::core)
set_target_properties(kme_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(kme-sim-check tools/sim_check.cpp)
target_link_libraries(kme-sim-check PRIVATE kme::sim)

if(KME_BUILD_TESTS)
  add_executable(sim_test tests/mujoco_sim_test.cpp)
  target_link_libraries(sim_test PRIVATE kme::sim GTest::gtest_main)
  target_compile_definitions(sim_test PRIVATE KME_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    KME_SIM_TESTDATA="${PROJECT_SOURCE_DIR}/body/tests/testdata")
  gtest_discover_tests(sim_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS sim)
endif()
