# sim/ - kme_sim: MuJoCo simulation of a Nao H25 (no dependency on other KME code).
#
# MuJoCo: Debian's libmujoco-dev (2.2.2) ships a CMake package, but its mujoco::mujoco target
# lists /usr/include/libqhull_r/ (not installed) as an include directory, which makes the generate
# step fail, and its config also requires OpenGL. So use the plain header + library instead.
if(NOT TARGET kme_sim_mujoco)
  find_path(KME_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(KME_MUJOCO_LIBRARY NAMES mujoco)
  if(NOT KME_MUJOCO_INCLUDE_DIR OR NOT KME_MUJOCO_LIBRARY)
    message(FATAL_ERROR "sim: MuJoCo not found (Debian/Ubuntu: apt install libmujoco-dev)")
  endif()
  add_library(kme_sim_mujoco UNKNOWN IMPORTED GLOBAL)
  set_target_properties(kme_sim_mujoco PROPERTIES
    IMPORTED_LOCATION "${KME_MUJOCO_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${KME_MUJOCO_INCLUDE_DIR}")
endif()

add_library(kme_sim STATIC src/nao_sim.cpp src/geometry.cpp)
add_library(kme::sim ALIAS kme_sim)
target_include_directories(kme_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(kme_sim PUBLIC cxx_std_20)
target_link_libraries(kme_sim PRIVATE kme_sim_mujoco)
set_target_properties(kme_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)

# the model is bundled data (data/models/nao.xml); the top level copies data/ to <build>/share/kme
set(KME_SIM_SOURCE_MODEL ${PROJECT_SOURCE_DIR}/data/models/nao.xml)

add_executable(kme-sim-check tools/nao_sim_check.cpp)
target_link_libraries(kme-sim-check PRIVATE kme::sim)
target_compile_definitions(kme-sim-check PRIVATE KME_SIM_DEFAULT_MODEL="${KME_SIM_SOURCE_MODEL}")

if(KME_BUILD_TESTS)
  add_executable(sim_test tests/nao_sim_test.cpp)
  target_link_libraries(sim_test PRIVATE kme::sim kme_sim_mujoco GTest::gtest_main)
  target_compile_definitions(sim_test PRIVATE KME_SIM_MODEL_PATH="${KME_SIM_SOURCE_MODEL}")
  gtest_discover_tests(sim_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS sim)
endif()
