cmake_minimum_required(VERSION 3.22)
project(kme VERSION 0.1.0 DESCRIPTION "KME - Kouretes Motion Editor, new implementation" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "build type" FORCE)
endif()

# programs land in build/bin, bundled data in build/share/kme
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(KME_SHARE_DIR ${CMAKE_BINARY_DIR}/share/kme)

option(KME_BUILD_TESTS "build the unit and integration tests" ON)
option(KME_BUILD_BENCH "build the benchmarks in bench/" ON)
# without MuJoCo (e.g. on a robot's own computer): no sim backend, no viewer, kinematic emulators
option(KME_WITH_MUJOCO "build the MuJoCo simulation (sim backend, viewer, physics in kme-emu)" ON)
# kme robust and kme refine over the processes of mpirun / srun, where Open MPI is found (docs/refine.md)
option(KME_WITH_MPI "spread kme robust's and kme refine's rollouts over processes with Open MPI, where found" ON)
# kme-server --dds: ROS 2 topics over Cyclone DDS, where found (server/dds, docs/ros2.md); its
# message types are C that idlc writes, so C is enabled here, above every target that compiles them
option(KME_WITH_DDS "kme-server --dds: ROS 2 joint_states and joint_trajectory over Cyclone DDS, where found" ON)
if(KME_WITH_DDS AND NOT KME_FUZZ)  # (the fuzz targets need none of it, and clang's flags are not gcc's)
  find_package(CycloneDDS CONFIG QUIET)
  if(CycloneDDS_FOUND)
    enable_language(C)
  endif()
endif()

# AddressSanitizer + UndefinedBehaviorSanitizer (with float-cast-overflow, which GCC's "undefined"
# leaves out) on everything, editor included; the first finding ends the program (preset "sanitize",
# tools/test.sh --sanitize)
option(KME_SANITIZE "build everything with ASan and UBSan" OFF)
# libFuzzer targets in fuzz/ (clang only; tools/fuzz.sh): the code under test gets coverage too
option(KME_FUZZ "build the fuzz targets as libFuzzer programs (clang)" OFF)
set(KME_SANITIZERS -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=undefined,float-cast-overflow
                   -fno-omit-frame-pointer)
if(KME_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "KME_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14, or use tools/fuzz.sh")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link ${KME_SANITIZERS})
  add_link_options(${KME_SANITIZERS})
elseif(KME_SANITIZE)
  # -O1 -g1 (after the build type's -O2 -g): the usual ASan setting, about half the compile time of
  # -O2 -g on the 2-core CI machine, and stack traces still name function, file and line
  add_compile_options(${KME_SANITIZERS} -O1 -g1)
  add_link_options(${KME_SANITIZERS})
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
# no fused multiply-add contraction: libkme and the executor must interpolate bit for bit alike
add_compile_options($<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)

include(GNUInstallDirs)
if(KME_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# copy bundled robots, motions, behaviours and joint maps beside the programs (build/share/kme)
file(GLOB KME_DATA_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/data/robots/* ${CMAKE_SOURCE_DIR}/data/motions/*
  ${CMAKE_SOURCE_DIR}/data/behaviours/* ${CMAKE_SOURCE_DIR}/data/maps/*)
add_custom_target(kme_data ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_SOURCE_DIR}/data ${KME_SHARE_DIR}
  DEPENDS ${KME_DATA_FILES}
  COMMENT "copying bundled robots and motions to ${KME_SHARE_DIR}")
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/kme)
# the documentation, which the editor's Help > Documentation opens (share/doc/kme)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)

# layers, each depending only on the ones above it (the order is cmake/layers.txt; the
# layer_order test checks every target's links and every file's includes against it)
include(cmake/kme_backends.cmake)
add_subdirectory(executor)      # dependency-free header for robot controllers
add_subdirectory(libkme)        # toolkit-free core
if(KME_WITH_MUJOCO)
  add_subdirectory(body)        # the robot's body: kinematics, balance, IK on its MuJoCo model
  add_subdirectory(sim)         # MuJoCo physics of the robot's model (stands on body)
endif()
add_subdirectory(runtime)       # plays motions on hardware: the interface, ideal and sim backends, the control loop
if(KME_WITH_MUJOCO)
  add_subdirectory(analysis)    # is a motion safe? feasibility, fixes, physics check, robustness
endif()
add_subdirectory(protocol)      # the wire protocol, no sockets
add_subdirectory(devices)       # bytes of real hardware: servo buses, LoLA
if(KME_BUILD_TESTS)
  add_subdirectory(testing)     # helpers for integration tests
endif()
if(EXISTS ${CMAKE_SOURCE_DIR}/client/CMakeLists.txt)
  add_subdirectory(client)      # client library (no Qt) for the CLI, tests and editor
endif()
add_subdirectory(server)        # kme-server: backends, control loop, network
add_subdirectory(emu)           # kme-emu: emulated hardware (servo bus, LoLA) for tests and demos
add_subdirectory(cli)           # kme command line tool
if(EXISTS ${CMAKE_SOURCE_DIR}/editor/CMakeLists.txt)
  add_subdirectory(editor)      # kme-editor (Qt 6)
endif()
add_subdirectory(fuzz)          # fuzz targets for every parser (replayed as tests, or libFuzzer)
add_subdirectory(examples/controller)
if(KME_BUILD_TESTS)
  add_subdirectory(testing/faults)  # the fault suite: killed, stopped, cut, hardware gone, disk full
endif()
if(KME_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# the CMake package: find_package(kme) gives kme::executor and kme::core (docs/package.md)
include(CMakePackageConfigHelpers)
set(KME_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/kme)
install(EXPORT kmeExecutorTargets NAMESPACE kme:: DESTINATION ${KME_CMAKE_DIR} COMPONENT dev)
install(EXPORT kmeCoreTargets NAMESPACE kme:: DESTINATION ${KME_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(cmake/kmeConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/kmeConfig.cmake
  INSTALL_DESTINATION ${KME_CMAKE_DIR} PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/kmeConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/kmeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/kmeConfigVersion.cmake
  DESTINATION ${KME_CMAKE_DIR} COMPONENT dev)
# Debian packages (cd build && cpack -G DEB): kme (the programs and the bundled data) and libkme-dev
# (headers, the core library, the CMake package); docs/package.md
set(CPACK_PACKAGE_NAME kme)
set(CPACK_PACKAGE_VENDOR "KME developers")
set(CPACK_PACKAGE_CONTACT "KME developers <kme@example.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "design motions for robots with many joints (Kouretes Motion Editor)")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)  # the debug information stays in the build
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL Unspecified dev)
set(CPACK_DEBIAN_UNSPECIFIED_PACKAGE_NAME kme)
set(CPACK_DEBIAN_UNSPECIFIED_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_UNSPECIFIED_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_UNSPECIFIED_PACKAGE_SECTION science)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME libkme-dev)
set(CPACK_DEBIAN_DEV_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "libpugixml-dev, nlohmann-json3-dev, libyaml-cpp-dev")
set(CPACK_DEBIAN_DEV_DESCRIPTION "KME's core library, its motion executor header and the CMake package find_package(kme)")
include(CPack)

if(KME_BUILD_TESTS)
  # installed into a prefix, moved, then used by examples/controller and a program of one's own
  # (a sanitized libkme needs the sanitizers in its users: there only the header-only executor)
  set(KME_PACKAGE_TEST_CORE core)
  if(KME_SANITIZE)
    set(KME_PACKAGE_TEST_CORE "")
  endif()
  add_test(NAME package_install
    COMMAND bash ${CMAKE_SOURCE_DIR}/testing/package_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} ${KME_PACKAGE_TEST_CORE})
  set_tests_properties(package_install PROPERTIES TIMEOUT 600 LABELS package)
endif()

# the layers go one way: what every target links, written for the layer_order test, which checks
# it and every source file's includes against the order in cmake/layers.txt (docs/architecture.md)
include(cmake/layer_links.cmake)
kme_write_layer_links(${CMAKE_BINARY_DIR}/layer_links.txt)
if(KME_BUILD_TESTS)
  # docs/cli.md is every program's and command's --help (tools/cli-reference.sh writes it)
  if(TARGET kme AND TARGET kme-server AND TARGET kme-emu AND TARGET kme-editor)
    add_test(NAME cli_reference COMMAND bash ${CMAKE_SOURCE_DIR}/testing/cli_reference.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
    set_tests_properties(cli_reference PROPERTIES TIMEOUT 240)  # every program's --help, each one a process: ~26 s under ASan on an idle 2-core machine
  endif()
  add_test(NAME layer_order
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_SOURCE_DIR} -DLINKS=${CMAKE_BINARY_DIR}/layer_links.txt
                   -P ${CMAKE_SOURCE_DIR}/cmake/check_layers.cmake)
endif()
