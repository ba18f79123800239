# libkme: the toolkit-free core (no GUI, no sockets, no physics engine)
find_package(pugixml REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(yaml-cpp REQUIRED)  # ROS 2 play_motion2 files

add_library(kme_core STATIC
  src/diagnostics.cpp
  src/numbers.cpp
  src/robot.cpp
  src/robot_xml.cpp
  src/robot_xml_structure.cpp
  src/robot_write.cpp
  src/robot_hardware.cpp
  src/motion.cpp
  src/motion_edit.cpp
  src/joint_trajectory.cpp
  src/coupling.cpp
  src/transform.cpp
  src/retarget.cpp
  src/check.cpp
  src/behaviour_file.cpp
  src/behaviour_text.cpp
  src/interpolation/joint_limits.cpp
  src/interpolation/prepared_motion.cpp
  src/interpolation/trajectory.cpp
  src/interpolation/executor_file.cpp
  src/interpolation/playback.cpp
  src/interpolation/resample.cpp
  src/interpolation/reduce.cpp
  src/formats/motion_file.cpp
  src/formats/registry.cpp
  src/formats/legacy_kme.cpp
  src/formats/native.cpp
  src/formats/csv.cpp
  src/formats/runswift_pos.cpp
  src/formats/webots_motion.cpp
  src/formats/choregraphe.cpp
  src/formats/choregraphe_keys.cpp
  src/formats/choregraphe_python.cpp
  src/formats/choregraphe_timeline.cpp
  src/formats/bhuman_mof.cpp
  src/formats/bhuman_cfg.cpp
  src/formats/bhuman_keyframes.cpp
  src/formats/bhuman_keyframes_write.cpp
  src/formats/container.cpp
  src/formats/robotis_action.cpp
  src/formats/robotis_action_write.cpp
  src/formats/write_loss.cpp
  src/formats/qianim_write.cpp
  src/formats/play_motion2.cpp
  src/formats/pypot_move.cpp
  src/formats/fcp_slots.cpp
)
add_library(kme::core ALIAS kme_core)
target_include_directories(kme_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# kme::executor: its number rule (numbers.cpp) and its kme_text functions (legacy_kme.cpp) are
# the ones libkme reads numbers and .kme text with
target_link_libraries(kme_core PRIVATE kme::executor pugixml::pugixml nlohmann_json::nlohmann_json yaml-cpp)
# behaviour_file.hpp hands out the executor's behaviour tree: its header is public, its
# -ffp-contract=off stays with the code that interpolates
target_include_directories(kme_core PUBLIC $<BUILD_INTERFACE:$<TARGET_PROPERTY:kme_executor,INTERFACE_INCLUDE_DIRECTORIES>>)
target_compile_features(kme_core PUBLIC cxx_std_20)
# bundled robots are found beside the program (<bin>/../share/kme/robots: build/share/kme, which
# the build keeps up to date, or an installed prefix), never by a build-tree path compiled in
add_dependencies(kme_core kme_data)
set_target_properties(kme_core PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME core)
# installed: the library, its headers and find_package(kme COMPONENTS core) (cmake/kmeConfig.cmake.in)
install(TARGETS kme_core EXPORT kmeCoreTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(DIRECTORY include/kme DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)

if(KME_BUILD_TESTS)
  add_subdirectory(tests)
endif()
