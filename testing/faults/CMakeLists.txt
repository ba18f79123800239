# The fault suite (issue 12): real programs hurt the way the field hurts them — a controller
# killed or stopped, a connection cut mid-line, the robot's hardware gone mid-motion, the disk full
# during a save — and the robot holds, nothing is lost, every error says what happened.
add_executable(fault_test fault_controller_test.cpp fault_backend_test.cpp fault_disk_test.cpp)
target_link_libraries(fault_test PRIVATE kme::client kme::core kme::testing GTest::gtest GTest::gtest_main)
target_compile_definitions(fault_test PRIVATE
  KME_CLI_BINARY="$<TARGET_FILE:kme>"
  $<$<TARGET_EXISTS:kme-emu>:KME_EMU_BINARY="$<TARGET_FILE:kme-emu>">)
add_dependencies(fault_test kme-server kme)
if(TARGET kme-emu)
  add_dependencies(fault_test kme-emu)
endif()
gtest_discover_tests(fault_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120 LABELS faults)
