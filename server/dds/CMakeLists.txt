# kme_server_dds: kme-server --dds, ROS 2 topics over plain DDS (Eclipse Cyclone DDS; docs/ros2.md).
# Optional: without Cyclone DDS (Debian: cyclonedds-dev and cyclonedds-tools, for idlc) or with
# KME_WITH_DDS=OFF, kme-server is built without it and --dds says so.
# (KME_WITH_DDS and find_package(CycloneDDS): the top-level CMakeLists.txt)
if(NOT KME_WITH_DDS)
  return()
endif()
find_program(KME_IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT KME_IDLC)
  message(STATUS "server/dds: Cyclone DDS or its idlc not found (Debian: apt install cyclonedds-dev cyclonedds-tools): "
                 "kme-server is built without --dds")
  return()
endif()
# the ROS 2 messages as C types and Cyclone's type descriptors: @final, no XTypes type information
# (as rmw_cyclonedds puts them on the wire)
idlc_generate(TARGET kme_ros2_messages FILES ${CMAKE_CURRENT_SOURCE_DIR}/idl/ros2_messages.idl
  DEFAULT_EXTENSIBILITY final NO_TYPE_INFO)
# compiled once, for the bridge, the dds backend (server/hardware/dds) and bench_dds: idlc's target
# hands its sources to every target linking it, which would define the types twice in kme-server
add_library(kme_ros2_types STATIC)
target_link_libraries(kme_ros2_types PRIVATE kme_ros2_messages PUBLIC CycloneDDS::ddsc)
target_include_directories(kme_ros2_types PUBLIC ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_target_properties(kme_ros2_types PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(kme_server_dds STATIC src/dds_bridge.cpp src/discovery.cpp)
add_library(kme::server_dds ALIAS kme_server_dds)
target_include_directories(kme_server_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kme_server_dds PUBLIC kme::core kme::runtime kme_server_net PRIVATE kme_ros2_types)
target_compile_features(kme_server_dds PUBLIC cxx_std_20)
# programs linking it know they have --dds
target_compile_definitions(kme_server_dds PUBLIC KME_HAVE_DDS=1)

if(KME_BUILD_TESTS)
  # the tests speak ROS 2 from their own IDL, written from the message definitions, not the bridge's
  idlc_generate(TARGET kme_dds_test_messages FILES ${CMAKE_CURRENT_SOURCE_DIR}/tests/ros2_wire.idl
    DEFAULT_EXTENSIBILITY final NO_TYPE_INFO)
  file(GLOB KME_SERVER_DDS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*_test.cpp)
  add_executable(server_dds_test ${KME_SERVER_DDS_TESTS})
  target_link_libraries(server_dds_test PRIVATE kme_dds_test_messages CycloneDDS::ddsc kme::testing kme::client kme::core
    GTest::gtest GTest::gtest_main)
  add_dependencies(server_dds_test kme-server)
  gtest_discover_tests(server_dds_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS server)
endif()
