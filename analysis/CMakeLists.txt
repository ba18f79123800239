# analysis/ - kme_analysis: is a motion safe to play? Feasibility along the resolved trajectory
# (limits, speeds, accelerations, self-collision, balance, ZMP, torques by inverse dynamics), fixes
# (stretch, clamp), the physics check on the simulator, randomized robustness trials, and refining a
# motion by CMA-ES over them (kme refine). Stands on libkme, the body layer, the simulator and the
# runtime (its control loop and sim backend, which the physics check plays on); no Qt, no sockets.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

add_library(kme_analysis STATIC
  src/self_collision.cpp
  src/fixed_feet.cpp
  src/analysis.cpp
  src/fix.cpp
  src/sim_check.cpp
  src/check_rig.cpp
  src/sim_start.cpp
  src/behaviour_sim.cpp
  src/robust.cpp
  src/rollout_runner.cpp
  src/cmaes.cpp
  src/refine.cpp
)
add_library(kme::analysis ALIAS kme_analysis)
target_include_directories(kme_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kme_analysis PUBLIC kme::core kme::body kme::sim PRIVATE Eigen3::Eigen Threads::Threads)
# the physics check plays on the runtime's control loop and sim backend, as kme-server does (sim_check.cpp)
target_link_libraries(kme_analysis PRIVATE kme::runtime_sim kme::runtime)
target_compile_features(kme_analysis PUBLIC cxx_std_20)

# kme_analysis_mpi: the Open MPI rollout runner (mpi_runner.hpp), only where MPI is found; kme links it
# and initializes MPI only when mpirun or srun started it
if(KME_WITH_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)  # MPI's C interface from C++, without the deprecated C++ bindings
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    add_library(kme_analysis_mpi STATIC src/mpi_runner.cpp)
    add_library(kme::analysis_mpi ALIAS kme_analysis_mpi)
    target_link_libraries(kme_analysis_mpi PUBLIC kme::analysis PRIVATE MPI::MPI_CXX Threads::Threads)
    message(STATUS "kme robust / kme refine: MPI ${MPI_CXX_VERSION} found, rollouts over mpirun's processes")
  else()
    message(STATUS "kme robust / kme refine: no MPI found (Debian: libopenmpi-dev), threads only")
  endif()
endif()

if(KME_BUILD_TESTS)
  file(GLOB KME_ANALYSIS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*_test.cpp)
  add_executable(analysis_test ${KME_ANALYSIS_TESTS})
  target_link_libraries(analysis_test PRIVATE kme::analysis kme::testing Eigen3::Eigen GTest::gtest GTest::gtest_main)
  target_include_directories(analysis_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  target_compile_definitions(analysis_test PRIVATE KME_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
    KME_ANALYSIS_TESTDATA="${CMAKE_CURRENT_SOURCE_DIR}/tests/testdata")
  gtest_discover_tests(analysis_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS analysis)
endif()
