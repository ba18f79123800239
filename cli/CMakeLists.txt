# kme: the command line tool (inspect, check, convert motions; list robots; play on a kme-server)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

set(KME_CLI_VERSION "${CMAKE_PROJECT_VERSION}")
if(NOT KME_CLI_VERSION)
  set(KME_CLI_VERSION "0.1.0")
endif()

add_executable(kme
  main.cpp
  cli_common.cpp
  commands_files.cpp
  commands_retarget.cpp
  commands_robots.cpp
  commands_robot.cpp
  commands_fleet.cpp
  commands_record.cpp
  commands_sim.cpp
  server_session.cpp
  commands_servo.cpp
  commands_body.cpp
  commands_sample.cpp
  commands_check.cpp
  commands_sim_check.cpp
  commands_behaviour.cpp
  commands_robust.cpp
  commands_refine.cpp
)
target_link_libraries(kme PRIVATE kme::core kme::client kme::servo_bus CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(kme PRIVATE KME_VERSION="${KME_CLI_VERSION}")
# kme ik, balance, robot import need the body layer (MuJoCo); without it they say so
# kme play --dds-domain: fleets found by their DDS announcements (server/dds)
if(TARGET kme_server_dds)
  target_link_libraries(kme PRIVATE kme::server_dds)
endif()
if(TARGET kme_body)
  target_sources(kme PRIVATE commands_balance.cpp)
  target_link_libraries(kme PRIVATE kme::body)
  target_compile_definitions(kme PRIVATE KME_HAVE_BODY=1)
endif()
# kme check's analysis (collision, balance, ZMP, torque), fix, robust, refine and check --sim
if(TARGET kme_analysis)
  target_sources(kme PRIVATE commands_fix.cpp)
  target_link_libraries(kme PRIVATE kme::analysis)
  target_compile_definitions(kme PRIVATE KME_HAVE_ANALYSIS=1)
endif()
# kme robust and refine under mpirun: the Open MPI rollout runner (analysis/src/mpi_runner.cpp)
if(TARGET kme_analysis_mpi)
  target_link_libraries(kme PRIVATE kme::analysis_mpi)
  target_compile_definitions(kme PRIVATE KME_HAVE_MPI=1)
endif()
install(TARGETS kme)

if(KME_BUILD_TESTS)
  add_subdirectory(tests)
endif()
