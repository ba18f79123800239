# kme_cli_test: runs the built kme program and checks exit codes, stdout and stderr
add_executable(kme_cli_test cli_test.cpp cli_robots_test.cpp cli_model_test.cpp)
target_link_libraries(kme_cli_test PRIVATE kme::core kme::executor kme::testing nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
add_dependencies(kme_cli_test kme)
target_compile_definitions(kme_cli_test PRIVATE
  KME_EXE="$<TARGET_FILE:kme>")
gtest_discover_tests(kme_cli_test DISCOVERY_TIMEOUT 30)

# kme_cli_robot_test: kme play, capture, sensors, stiffness against the real kme-server
if(TARGET kme-server)
  add_executable(kme_cli_robot_test cli_robot_test.cpp)
  target_link_libraries(kme_cli_robot_test PRIVATE kme::client kme::testing nlohmann_json::nlohmann_json
    GTest::gtest GTest::gtest_main)
  add_dependencies(kme_cli_robot_test kme kme-server)
  target_compile_definitions(kme_cli_robot_test PRIVATE
    KME_EXE="$<TARGET_FILE:kme>"
    KME_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../data")
  # kme play --dds-domain, where kme was built with DDS
  if(TARGET kme_server_dds)
    target_compile_definitions(kme_cli_robot_test PRIVATE KME_TEST_DDS=1)
  endif()
  gtest_discover_tests(kme_cli_robot_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120 LABELS client)
endif()

# kme_cli_body_test: kme ik, balance and robot import (the body layer through the CLI)
if(TARGET kme_body)
add_executable(kme_cli_body_test cli_body_test.cpp)
target_link_libraries(kme_cli_body_test PRIVATE kme::core kme::testing nlohmann_json::nlohmann_json GTest::gmock
  GTest::gtest GTest::gtest_main)
add_dependencies(kme_cli_body_test kme)
target_compile_definitions(kme_cli_body_test PRIVATE KME_EXE="$<TARGET_FILE:kme>"
  KME_DATA_DIR="${PROJECT_SOURCE_DIR}/data" KME_BODY_TESTDATA="${PROJECT_SOURCE_DIR}/body/tests/testdata")
gtest_discover_tests(kme_cli_body_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS body)
endif()

# kme_cli_sim_test: kme sim against the real kme-server on the MuJoCo Nao
if(TARGET kme-server AND KME_WITH_MUJOCO)
  add_executable(kme_cli_sim_test cli_sim_test.cpp cli_record_test.cpp)
  target_link_libraries(kme_cli_sim_test PRIVATE kme::client kme::testing nlohmann_json::nlohmann_json
    GTest::gtest GTest::gtest_main)
  add_dependencies(kme_cli_sim_test kme kme-server)
  target_compile_definitions(kme_cli_sim_test PRIVATE KME_EXE="$<TARGET_FILE:kme>")
  gtest_discover_tests(kme_cli_sim_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120 LABELS client)
endif()

# the README's layout table names every top-level folder, and only those
add_test(NAME readme_layout COMMAND bash ${CMAKE_SOURCE_DIR}/testing/readme_layout.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(readme_layout PROPERTIES TIMEOUT 30)

# docs/benchmarks.md's sections measured the code as it is: each section's recorded commit holds
# the last change to what it measures (bench/measures.txt)
add_test(NAME bench_staleness COMMAND bash ${CMAKE_SOURCE_DIR}/testing/bench_staleness.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(bench_staleness PROPERTIES TIMEOUT 60)

# the README's shell snippets, run as printed (testing/readme_snippets.sh says how they are marked)
if(TARGET kme-server)
  add_test(NAME readme_snippets
    COMMAND bash ${CMAKE_SOURCE_DIR}/testing/readme_snippets.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(readme_snippets PROPERTIES TIMEOUT 300 LABELS client)
endif()

# kme_cli_check_test: kme check's analysis (collision, balance, ZMP, torque), fix, robust, refine, check --sim
if(TARGET kme_analysis)
add_executable(kme_cli_check_test cli_check_test.cpp cli_fix_test.cpp cli_sim_check_test.cpp cli_robust_test.cpp
  cli_refine_test.cpp cli_behaviour_test.cpp)
target_link_libraries(kme_cli_check_test PRIVATE kme::testing nlohmann_json::nlohmann_json GTest::gmock
  GTest::gtest GTest::gtest_main)
add_dependencies(kme_cli_check_test kme kme_data)
target_compile_definitions(kme_cli_check_test PRIVATE KME_EXE="$<TARGET_FILE:kme>"
  KME_DATA_DIR="${PROJECT_SOURCE_DIR}/data" KME_CLI_TESTDATA="${CMAKE_CURRENT_SOURCE_DIR}/testdata")
gtest_discover_tests(kme_cli_check_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS analysis)
endif()

# kme_cli_mpi_test: kme robust and refine under mpirun on 1, 2 and 3 processes (byte-identical
# results, rank 0 alone prints, a lost rank named); skipped, saying why, without mpirun or MPI
if(TARGET kme_analysis)
  find_program(KME_MPIRUN NAMES mpirun mpiexec DOC "Open MPI's mpirun, for kme_cli_mpi_test")
  add_executable(kme_cli_mpi_test cli_mpi_test.cpp)
  target_link_libraries(kme_cli_mpi_test PRIVATE kme::testing nlohmann_json::nlohmann_json GTest::gmock GTest::gtest
    GTest::gtest_main)
  add_dependencies(kme_cli_mpi_test kme kme_data)
  target_compile_definitions(kme_cli_mpi_test PRIVATE KME_EXE="$<TARGET_FILE:kme>"
    KME_MPIRUN="$<$<BOOL:${KME_MPIRUN}>:${KME_MPIRUN}>")
  if(TARGET kme_analysis_mpi)
    target_compile_definitions(kme_cli_mpi_test PRIVATE KME_HAVE_MPI=1)
  endif()
  # (the test turns LeakSanitizer off for the ranks itself: Open MPI's allocations held at exit are
  # no leak of kme's; a list of labels here would split the PROPERTIES pairs)
  gtest_discover_tests(kme_cli_mpi_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS mpi TIMEOUT 300)
endif()
