# benchmarks; `cmake --build <dir> --target bench` runs them and updates docs/benchmarks.md

# kme_bench_report: what the benchmarks share for their reports (formatting, machine and build,
# publish_section into docs/benchmarks.md)
add_library(kme_bench_report STATIC report.cpp)
target_include_directories(kme_bench_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(kme_bench_report PRIVATE KME_BENCH_CONFIG="$<CONFIG>")
if(KME_BUILD_TESTS)
  add_executable(bench_report_test tests/report_test.cpp)
  target_link_libraries(bench_report_test PRIVATE kme_bench_report GTest::gtest GTest::gtest_main)
  gtest_discover_tests(bench_report_test DISCOVERY_TIMEOUT 60)
endif()

# bench_executor: Executor::tick against a bare 25-joint interpolation loop
add_executable(bench_executor bench_executor.cpp)
target_link_libraries(bench_executor PRIVATE kme::executor kme_bench_report)

# bench_executor_load: time and peak memory of loading a ~60 MiB .kmx against reading its bytes
add_executable(bench_executor_load bench_executor_load.cpp)
target_link_libraries(bench_executor_load PRIVATE kme::executor kme_bench_report)
add_custom_target(bench-executor-load
  COMMAND bench_executor_load --write ${CMAKE_SOURCE_DIR}/docs/benchmarks.md
  DEPENDS bench_executor_load
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
  COMMENT "running bench_executor_load, updating docs/benchmarks.md"
  USES_TERMINAL)

# bench_formats: reading a 100,000-pose motion in each format against the same motion as CSV
add_executable(bench_formats bench_formats.cpp)
target_link_libraries(bench_formats PRIVATE kme::core kme_bench_report)
add_custom_target(bench-formats
  COMMAND bench_formats --write ${CMAKE_SOURCE_DIR}/docs/benchmarks.md
  DEPENDS bench_formats
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
  COMMENT "running bench_formats, updating docs/benchmarks.md"
  USES_TERMINAL)

add_custom_target(bench
  COMMAND bench_executor --write ${CMAKE_SOURCE_DIR}/docs/benchmarks.md
  DEPENDS bench_executor
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
  COMMENT "running bench_executor, updating docs/benchmarks.md"
  USES_TERMINAL)

# bench_motion: the motion model per kind against a plain lerp, the server's cycle with a 10000-pose
# spline motion against idle, resolving 100000 poses against copying them
if(TARGET kme_runtime)
  add_executable(bench_motion bench_motion.cpp)
  target_link_libraries(bench_motion PRIVATE kme::core kme::runtime kme_bench_report)
  add_custom_target(bench-motion
    COMMAND bench_motion --write ${CMAKE_SOURCE_DIR}/docs/benchmarks.md
    DEPENDS bench_motion
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    COMMENT "running bench_motion, updating docs/benchmarks.md"
    USES_TERMINAL)
endif()

# bench_behaviour: a behaviour's cost per cycle in the executor and on kme-server's loop, against
# the cycle without it
if(TARGET kme_runtime)
  add_executable(bench_behaviour bench_behaviour.cpp)
  target_link_libraries(bench_behaviour PRIVATE kme::core kme::runtime kme_bench_report)
  add_custom_target(bench-behaviour
    COMMAND bench_behaviour --write ${CMAKE_SOURCE_DIR}/docs/benchmarks.md
    DEPENDS bench_behaviour
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    COMMENT "running bench_behaviour, updating docs/benchmarks.md"
    USES_TERMINAL)
endif()

# bench_server: kme-server's round trip, slider latency and backlog against a raw TCP echo baseline
# in the same run (starts the real kme-server); `--target bench-server` updates docs/benchmarks.md
if(TARGET kme-server AND TARGET kme_client)
  find_package(Threads REQUIRED)
  add_executable(bench_server bench_server.cpp server/processes.cpp server/measurements.cpp server/figures.cpp)
  target_link_libraries(bench_server PRIVATE kme::client kme::protocol kme_bench_report Threads::Threads)
  target_compile_definitions(bench_server PRIVATE KME_SERVER_BINARY="$<TARGET_FILE:kme-server>")
  add_dependencies(bench_server kme-server)
  add_custom_target(bench-server
    COMMAND bench_server --write ${CMAKE_SOURCE_DIR}/docs/benchmarks.md
    DEPENDS bench_server
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    COMMENT "running bench_server, updating docs/benchmarks.md"
    USES_TERMINAL)
endif()

# bench_record: a 100 Hz recording on the real kme-server (sim) against the plain pose stream in
# the same run, and its reduction to keyframes; `--target bench-record` updates docs/benchmarks.md
if(TARGET kme-server AND TARGET kme_client AND KME_WITH_MUJOCO)
  add_executable(bench_record bench_record.cpp server/processes.cpp)
  target_link_libraries(bench_record PRIVATE kme::client kme::protocol kme_bench_report Threads::Threads)
  target_compile_definitions(bench_record PRIVATE KME_SERVER_BINARY="$<TARGET_FILE:kme-server>")
  add_dependencies(bench_record kme-server)
  add_custom_target(bench-record
    COMMAND bench_record --write ${CMAKE_SOURCE_DIR}/docs/benchmarks.md
    DEPENDS bench_record
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    COMMENT "running bench_record (about a minute), updating docs/benchmarks.md"
    USES_TERMINAL)
endif()

# bench_dds: kme-server --dds's joint_states and trajectories, one way on loopback, against Cyclone
# DDS alone and raw UDP in the same run; `--target bench-dds` updates docs/benchmarks.md
if(TARGET kme-server AND TARGET kme_server_dds)
  add_executable(bench_dds bench_dds.cpp server/processes.cpp)
  target_link_libraries(bench_dds PRIVATE kme_ros2_types kme::testing kme_bench_report Threads::Threads)
  target_compile_definitions(bench_dds PRIVATE KME_SERVER_BINARY="$<TARGET_FILE:kme-server>")
  add_dependencies(bench_dds kme-server)
  add_custom_target(bench-dds
    COMMAND bench_dds --write ${CMAKE_SOURCE_DIR}/docs/benchmarks.md
    DEPENDS bench_dds
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    COMMENT "running bench_dds (about a minute), updating docs/benchmarks.md"
    USES_TERMINAL)
endif()

# bench_admission: with --token, the holder's time to control and the controller's round trip
# under a crowd of strangers, against the same with nobody else; `--target bench-admission`
if(TARGET kme-server AND TARGET kme_client)
  add_executable(bench_admission bench_admission.cpp server/processes.cpp)
  target_link_libraries(bench_admission PRIVATE kme::client kme::protocol kme_bench_report Threads::Threads)
  target_compile_definitions(bench_admission PRIVATE KME_SERVER_BINARY="$<TARGET_FILE:kme-server>")
  add_dependencies(bench_admission kme-server)
  add_custom_target(bench-admission
    COMMAND bench_admission --write ${CMAKE_SOURCE_DIR}/docs/benchmarks.md
    DEPENDS bench_admission
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    COMMENT "running bench_admission, updating docs/benchmarks.md"
    USES_TERMINAL)
endif()

# bench_hardware: LoLA answer latency (kme-server vs an echo client of the same socket) and a
# Dynamixel 2.0 cycle at 1 Mbaud (vs its bytes on the wire), against kme-emu;
# `--target bench-hardware` updates docs/benchmarks.md
if(TARGET kme-server AND TARGET kme-emu)
  find_package(Threads REQUIRED)
  add_executable(bench_hardware bench_hardware.cpp)
  target_link_libraries(bench_hardware PRIVATE kme::servo_bus kme::lola_protocol kme_bench_report Threads::Threads)
  target_compile_definitions(bench_hardware PRIVATE KME_SERVER_BINARY="$<TARGET_FILE:kme-server>"
    KME_EMU_BINARY="$<TARGET_FILE:kme-emu>")
  add_dependencies(bench_hardware kme-server kme-emu)
  add_custom_target(bench-hardware
    COMMAND bench_hardware --write ${CMAKE_SOURCE_DIR}/docs/benchmarks.md
    DEPENDS bench_hardware
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    COMMENT "running bench_hardware, updating docs/benchmarks.md"
    USES_TERMINAL)
endif()

# bench_body: a pose's kinematics, CoM and margin against bare mj_kinematics, and the IK solve of a
# drag step (a leg; the whole body with feet and CoM kept); `--target bench-body`
if(TARGET kme_body)
  add_executable(bench_body bench_body.cpp)
  target_link_libraries(bench_body PRIVATE kme::body kme_bench_report)
  add_custom_target(bench-body
    COMMAND bench_body --write ${CMAKE_SOURCE_DIR}/docs/benchmarks.md
    DEPENDS bench_body
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    COMMENT "running bench_body, updating docs/benchmarks.md"
    USES_TERMINAL)
endif()

# bench_view: the editor's 3D view frames per second at 1600x1000 with software GL (under Xvfb),
# against MuJoCo's bare mjr_render; and the editor idle and playing; `--target bench-view`
if(TARGET kme_editor_body AND TARGET kme-server AND TARGET kme_testing)
  add_executable(bench_view bench_view.cpp)
  target_link_libraries(bench_view PRIVATE kme_editor_body kme::testing kme_bench_report)
  target_compile_definitions(bench_view PRIVATE KME_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
  add_dependencies(bench_view kme-server)
  find_program(KME_BENCH_XVFB_RUN xvfb-run)
  if(KME_BENCH_XVFB_RUN)
    add_custom_target(bench-view
      COMMAND ${KME_BENCH_XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:bench_view> --write ${CMAKE_SOURCE_DIR}/docs/benchmarks.md
      DEPENDS bench_view
      WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
      COMMENT "running bench_view under Xvfb, updating docs/benchmarks.md"
      USES_TERMINAL)
  endif()
endif()

# bench_editor_idle: kme-editor connected to an idle kme-server (ideal backend) under Xvfb at
# 1280x800, its CPU from /proc, and what repaints while idle; `--target bench-editor-idle`
if(TARGET kme_editor_body AND TARGET kme-server AND TARGET kme-editor AND TARGET kme_testing)
  add_executable(bench_editor_idle bench_editor_idle.cpp)
  target_link_libraries(bench_editor_idle PRIVATE kme_editor_body kme::testing kme_bench_report)
  target_compile_definitions(bench_editor_idle PRIVATE KME_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
    KME_EDITOR_BINARY="$<TARGET_FILE:kme-editor>")
  add_dependencies(bench_editor_idle kme-server kme-editor)
  find_program(KME_BENCH_XVFB_RUN xvfb-run)
  if(KME_BENCH_XVFB_RUN)
    add_custom_target(bench-editor-idle
      COMMAND ${KME_BENCH_XVFB_RUN} -a -s "-screen 0 1280x800x24" $<TARGET_FILE:bench_editor_idle> --write ${CMAKE_SOURCE_DIR}/docs/benchmarks.md
      DEPENDS bench_editor_idle
      WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
      COMMENT "running bench_editor_idle under Xvfb, updating docs/benchmarks.md"
      USES_TERMINAL)
  endif()
endif()

# bench_analysis: kme check's analysis of a 10 s motion at 100 Hz on the Nao (whole and by part)
# against bare mj_forward on the same samples; `--target bench-analysis`
if(TARGET kme_analysis)
  add_executable(bench_analysis bench_analysis.cpp)
  target_link_libraries(bench_analysis PRIVATE kme::analysis kme_bench_report)
  add_custom_target(bench-analysis
    COMMAND bench_analysis --write ${CMAKE_SOURCE_DIR}/docs/benchmarks.md
    DEPENDS bench_analysis
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    COMMENT "running bench_analysis, updating docs/benchmarks.md"
    USES_TERMINAL)
endif()

# bench_sim_check: kme check --sim's simulated seconds per wall second against bare mj_step on the
# same model, and kme robust --trials 100 with 1 thread and every core; `--target bench-sim-check`
if(TARGET kme_analysis)
  add_executable(bench_sim_check bench_sim_check.cpp)
  target_link_libraries(bench_sim_check PRIVATE kme::analysis kme::sim kme_bench_report)
  add_custom_target(bench-sim-check
    COMMAND bench_sim_check --motion ${CMAKE_SOURCE_DIR}/data/motions/bow.kmotion --write ${CMAKE_SOURCE_DIR}/docs/benchmarks.md
    DEPENDS bench_sim_check
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    COMMENT "running bench_sim_check, updating docs/benchmarks.md"
    USES_TERMINAL)
endif()

# bench_standups: which stand-ups written for real robots the simulator stands up, from which lying
# start (docs/standups.md); the motions are given on its command line (docs/standups.md says where
# the public ones are), so it has no target that runs it
if(TARGET kme_analysis)
  add_executable(bench_standups bench_standups.cpp)
  target_link_libraries(bench_standups PRIVATE kme::analysis kme_bench_report)
endif()

# bench_resources: kme-server memory per session and after they close, a newcomer among 3,000 open
# connections, the largest accepted robot and motion files (time, peak memory) against reading
# their bytes; `--target bench-resources` updates docs/benchmarks.md
if(TARGET kme-server AND TARGET kme)
  find_package(Threads REQUIRED)
  add_executable(bench_resources bench_resources.cpp server/processes.cpp)
  target_link_libraries(bench_resources PRIVATE kme_bench_report Threads::Threads)
  target_compile_definitions(bench_resources PRIVATE KME_SERVER_BINARY="$<TARGET_FILE:kme-server>"
    KME_CLI_BINARY="$<TARGET_FILE:kme>")
  add_dependencies(bench_resources kme-server kme)
  add_custom_target(bench-resources
    COMMAND bench_resources --write ${CMAKE_SOURCE_DIR}/docs/benchmarks.md
    DEPENDS bench_resources
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    COMMENT "running bench_resources, updating docs/benchmarks.md"
    USES_TERMINAL)
endif()

# bench_mpi: kme robust and kme refine under mpirun -np 1 and 2 against threads only, the time per
# rollout of a bundled stand-up and the cost of 1,000 and 10,000 trials; `--target bench-mpi`
if(TARGET kme AND TARGET kme_analysis_mpi)
  find_program(KME_MPIRUN NAMES mpirun mpiexec DOC "Open MPI's mpirun, for kme_cli_mpi_test and bench_mpi")
  if(KME_MPIRUN)
    add_executable(bench_mpi bench_mpi.cpp)
    target_link_libraries(bench_mpi PRIVATE kme_bench_report)
    target_compile_definitions(bench_mpi PRIVATE KME_CLI_BINARY="$<TARGET_FILE:kme>" KME_MPIRUN="${KME_MPIRUN}")
    add_dependencies(bench_mpi kme)
    add_custom_target(bench-mpi
      COMMAND bench_mpi --motion ${CMAKE_SOURCE_DIR}/data/motions/stand-up-from-front.kmotion --write ${CMAKE_SOURCE_DIR}/docs/benchmarks.md
      DEPENDS bench_mpi
      WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
      COMMENT "running bench_mpi, updating docs/benchmarks.md"
      USES_TERMINAL)
  endif()
endif()
