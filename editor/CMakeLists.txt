# kme-editor: the Qt 6 graphical motion editor (docs: the KME paper, sections III.C and III.D).
# kme_editor_lib holds everything but main.cpp so the tests drive the same code as the program.
find_package(Qt6 6.2 REQUIRED COMPONENTS Widgets Test Network)

set(KME_EDITOR_SOURCES
  src/document.cpp
  src/motion_findings.cpp
  src/undo_commands.cpp
  src/pose_table_model.cpp
  src/joint_columns.cpp
  src/recovery.cpp
  src/robot_link.cpp
  src/fleet/fleet_dialog.cpp
  src/robot_controller.cpp
  src/robot_sync.cpp
  src/main_window.cpp
  src/file_actions.cpp
  src/editor_actions.cpp
  src/simulator_menu.cpp
  src/curves_lanes.cpp
  src/curves_model.cpp
  src/curves_view.cpp
  src/scrubber.cpp
  src/pose_operations.cpp
  src/panels/slider_panel.cpp
  src/panels/coupling_panel.cpp
  src/panels/connection_panel.cpp
  src/panels/stiffness_panel.cpp
  src/panels/sensor_panel.cpp
  src/panels/sequence_panel.cpp
  src/panels/playback_panel.cpp
  src/panels/sync_bar.cpp
  src/panels/status_label.cpp
  src/panels/message_panel.cpp
  src/panels/flow_layout.cpp
  src/panels/curves_panel.cpp
  src/panels/kind_delegate.cpp
  src/panels/store_scope_button.cpp
)

add_library(kme_editor_lib STATIC ${KME_EDITOR_SOURCES})
set_target_properties(kme_editor_lib PROPERTIES AUTOMOC ON)
target_include_directories(kme_editor_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(kme_editor_lib PUBLIC kme::core kme::client Qt6::Widgets Qt6::Network)
# Play on Several Robots: find the servers announced on a DDS domain (server/dds), where built
if(TARGET kme_server_dds)
  target_link_libraries(kme_editor_lib PRIVATE kme::server_dds)
endif()
target_compile_definitions(kme_editor_lib PRIVATE KME_VERSION="${CMAKE_PROJECT_VERSION}")

# the 3D view (the body layer: MuJoCo's model and renderer) in its own library, so the editor's
# core never depends on MuJoCo; the program has it when the body layer is built
if(TARGET kme_body)
  find_package(Qt6 6.2 COMPONENTS OpenGL)
endif()
if(TARGET kme_body AND NOT Qt6OpenGL_FOUND)
  message(WARNING "kme-editor: no 3D view (Qt's OpenGL module is missing: apt install libqt6opengl6-dev)")
elseif(TARGET kme_body)
  add_library(kme_editor_body STATIC
    src/body_view/body_scene.cpp
    src/body_view/body_view.cpp
    src/body_view/body_dock.cpp
    src/body_view/cartesian_drag.cpp
  )
  set_target_properties(kme_editor_body PROPERTIES AUTOMOC ON)
  target_include_directories(kme_editor_body PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(kme_editor_body PUBLIC kme_editor_lib kme::body kme::analysis Qt6::OpenGL)
endif()

# "Check in simulation" (kme check --sim in a dock): its own library over the analysis (MuJoCo)
if(TARGET kme_analysis)
  add_library(kme_editor_sim_check STATIC src/sim_check/sim_check_dock.cpp
    src/refine/refine_dialog.cpp src/refine/refine_curves.cpp)  # and Simulator > Refine... (kme refine)
  set_target_properties(kme_editor_sim_check PROPERTIES AUTOMOC ON)
  target_link_libraries(kme_editor_sim_check PUBLIC kme_editor_lib kme::analysis kme::body)
endif()

add_executable(kme-editor src/main.cpp)
set_target_properties(kme-editor PROPERTIES AUTOMOC ON)
target_link_libraries(kme-editor PRIVATE kme_editor_lib)
if(TARGET kme_editor_body)
  target_link_libraries(kme-editor PRIVATE kme_editor_body)
  target_compile_definitions(kme-editor PRIVATE KME_HAVE_BODY_VIEW=1)
endif()
if(TARGET kme_editor_sim_check)
  target_link_libraries(kme-editor PRIVATE kme_editor_sim_check)
  target_compile_definitions(kme-editor PRIVATE KME_HAVE_SIM_CHECK=1)
endif()
install(TARGETS kme-editor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# the Behaviour view (issue 21): a .kbeh as an outline edited node by node, played on the connected
# kme-server; the editor's core only (no MuJoCo). Its test drives the dock offscreen and a real server
add_library(kme_editor_behaviour STATIC src/behaviour/behaviour_model.cpp src/behaviour/behaviour_dock.cpp)
set_target_properties(kme_editor_behaviour PROPERTIES AUTOMOC ON)
target_link_libraries(kme_editor_behaviour PUBLIC kme_editor_lib)
target_link_libraries(kme-editor PRIVATE kme_editor_behaviour)
if(KME_BUILD_TESTS)
  add_executable(editor_behaviour_test tests/behaviour_view_test.cpp tests/test_util.cpp)
  set_target_properties(editor_behaviour_test PROPERTIES AUTOMOC ON)
  target_include_directories(editor_behaviour_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  target_link_libraries(editor_behaviour_test PRIVATE kme_editor_behaviour kme::testing Qt6::Test)
  target_compile_definitions(editor_behaviour_test PRIVATE KME_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
                             KME_EDITOR_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/tests")
  if(TARGET kme-server)
    add_dependencies(editor_behaviour_test kme-server)
  else()
    target_compile_definitions(editor_behaviour_test PRIVATE KME_SERVER_BINARY="kme-server-not-built")
  endif()
  add_test(NAME editor_behaviour_test COMMAND editor_behaviour_test)
  set_tests_properties(editor_behaviour_test PROPERTIES
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen;HOME=${CMAKE_CURRENT_BINARY_DIR}/test-home" TIMEOUT 120)
endif()

# Record by demonstration (issue 22): the Record button, the Recording bar and the live trace over
# kme::client's recording steps; its test records a limp arm the simulated hand moves (sim backend)
add_library(kme_editor_record STATIC src/record/record_controller.cpp src/record/record_edit.cpp src/record/record_bar.cpp)
set_target_properties(kme_editor_record PROPERTIES AUTOMOC ON)
target_link_libraries(kme_editor_record PUBLIC kme_editor_lib)
target_link_libraries(kme-editor PRIVATE kme_editor_record)
if(KME_BUILD_TESTS AND KME_WITH_MUJOCO)
  add_executable(editor_record_test tests/record_test.cpp tests/test_util.cpp)
  set_target_properties(editor_record_test PROPERTIES AUTOMOC ON)
  target_include_directories(editor_record_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  target_link_libraries(editor_record_test PRIVATE kme_editor_record kme::testing Qt6::Test)
  target_compile_definitions(editor_record_test PRIVATE KME_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
  if(TARGET kme-server)
    add_dependencies(editor_record_test kme-server)
  endif()
  add_test(NAME editor_record_test COMMAND editor_record_test)
  set_tests_properties(editor_record_test PROPERTIES
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen;HOME=${CMAKE_CURRENT_BINARY_DIR}/test-home" TIMEOUT 120 LABELS client)
endif()

if(KME_BUILD_TESTS)
  add_executable(editor_test
    tests/editor_test_main.cpp
    tests/offline_test.cpp
    tests/online_test.cpp
    tests/curves_test.cpp
    tests/timeline_test.cpp
    tests/curves_online_test.cpp
    tests/test_util.cpp)
  set_target_properties(editor_test PROPERTIES AUTOMOC ON)
  target_include_directories(editor_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  target_link_libraries(editor_test PRIVATE kme_editor_lib kme::testing kme::executor Qt6::Test)
  target_compile_definitions(editor_test PRIVATE
    KME_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
  if(TARGET kme-server)
    add_dependencies(editor_test kme-server)
  else()
    # the server is not built yet: the online tests skip themselves
    target_compile_definitions(editor_test PRIVATE KME_SERVER_BINARY="kme-server-not-built")
  endif()
  add_test(NAME editor_test COMMAND editor_test)
  set_tests_properties(editor_test PROPERTIES
    # settings and recovery files (Qt's test mode: ~/.qttest) in this build's own folder, so test
    # runs of several clones on one machine do not share them
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen;HOME=${CMAKE_CURRENT_BINARY_DIR}/test-home"
    TIMEOUT 300)
endif()

# the 3D view's tests: its scene and dock on the offscreen platform, and (editor_body_gl_test) the
# picture MuJoCo renders with software OpenGL under a virtual X server
if(KME_BUILD_TESTS AND TARGET kme_editor_body)
  add_executable(editor_body_test tests/body_view_test.cpp tests/test_util.cpp)
  set_target_properties(editor_body_test PROPERTIES AUTOMOC ON)
  target_include_directories(editor_body_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  target_link_libraries(editor_body_test PRIVATE kme_editor_body kme::testing Qt6::Test)
  target_compile_definitions(editor_body_test PRIVATE KME_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
  if(TARGET kme-server)
    add_dependencies(editor_body_test kme-server)
  endif()
  add_test(NAME editor_body_test COMMAND editor_body_test)
  # Cartesian posing in the 3D view: drags and typed targets, against real servers where connected
  add_executable(editor_drag_test tests/cartesian_drag_test.cpp tests/test_util.cpp)
  set_target_properties(editor_drag_test PROPERTIES AUTOMOC ON)
  target_include_directories(editor_drag_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  target_link_libraries(editor_drag_test PRIVATE kme_editor_body kme::testing Qt6::Test)
  target_compile_definitions(editor_drag_test PRIVATE KME_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
  if(TARGET kme-server)
    add_dependencies(editor_drag_test kme-server)
  endif()
  add_test(NAME editor_drag_test COMMAND editor_drag_test)
  set_tests_properties(editor_drag_test PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen;HOME=${CMAKE_CURRENT_BINARY_DIR}/test-home" TIMEOUT 300 LABELS body)
  set_tests_properties(editor_body_test PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen;HOME=${CMAKE_CURRENT_BINARY_DIR}/test-home" TIMEOUT 300 LABELS body)
  find_program(KME_XVFB_RUN xvfb-run)
  if(KME_XVFB_RUN)
    add_test(NAME editor_body_gl_test
             COMMAND ${KME_XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:editor_body_test> rendersTheRobotWithSoftwareOpenGL
                     theWindowShowsTheLabelsAndLetsTheMouseThroughWithSoftwareOpenGL anIdleConnectedEditorRepaintsNothing)
    set_tests_properties(editor_body_gl_test PROPERTIES ENVIRONMENT "KME_EDITOR_GL=1;HOME=${CMAKE_CURRENT_BINARY_DIR}/test-home" TIMEOUT 120 LABELS body)
    if(KME_SANITIZE)
      # Mesa's software driver (swrast_dri.so) is unloaded before exit, so LeakSanitizer cannot name
      # the frames of the blocks it keeps and no suppression can match them: leak checking is off
      # for this one test (address and undefined-behaviour errors are still fatal); the same editor
      # code runs with leak checking in editor_body_test on the offscreen platform
      set_property(TEST editor_body_gl_test PROPERTY ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::detect_leaks=0")
    endif()
    # the workbench's layout with the real 3D view (issue 25): at 1280x800 and 1920x1080
    add_executable(editor_layout_test tests/layout_test.cpp tests/test_util.cpp)
    set_target_properties(editor_layout_test PROPERTIES AUTOMOC ON)
    target_include_directories(editor_layout_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    target_link_libraries(editor_layout_test PRIVATE kme_editor_body kme::testing Qt6::Test)
    target_compile_definitions(editor_layout_test PRIVATE KME_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
    add_test(NAME editor_layout_test
             COMMAND ${KME_XVFB_RUN} -a -s "-screen 0 1920x1080x24" $<TARGET_FILE:editor_layout_test>)
    set_tests_properties(editor_layout_test PROPERTIES ENVIRONMENT "HOME=${CMAKE_CURRENT_BINARY_DIR}/test-home" TIMEOUT 120 LABELS body)
    if(KME_SANITIZE)
      # (as editor_body_gl_test: Mesa's software driver hides its frames from LeakSanitizer)
      set_property(TEST editor_layout_test PROPERTY ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::detect_leaks=0")
    endif()
  else()
    message(WARNING "editor_body_gl_test needs xvfb-run (apt install xvfb): the 3D view's rendering is not tested")
  endif()
endif()

# the editor starts where there is no OpenGL (offscreen): the 3D view says it is unavailable
if(KME_BUILD_TESTS AND TARGET kme_editor_body)
  add_test(NAME editor_starts_without_opengl
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/starts_without_opengl.sh $<TARGET_FILE:kme-editor>
                   ${CMAKE_SOURCE_DIR}/data/motions/wave.kmotion)
  set_tests_properties(editor_starts_without_opengl PROPERTIES
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen;HOME=${CMAKE_CURRENT_BINARY_DIR}/test-home" TIMEOUT 60)
endif()

# "Check in simulation": the dock in the main window on the offscreen platform, on the MuJoCo Nao
if(KME_BUILD_TESTS AND TARGET kme_editor_sim_check)
  add_executable(editor_sim_check_test tests/sim_check_dock_test.cpp tests/test_util.cpp)
  set_target_properties(editor_sim_check_test PROPERTIES AUTOMOC ON)
  target_include_directories(editor_sim_check_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  target_link_libraries(editor_sim_check_test PRIVATE kme_editor_sim_check kme::testing Qt6::Test)
  target_compile_definitions(editor_sim_check_test PRIVATE KME_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
  if(TARGET kme-server)
    add_dependencies(editor_sim_check_test kme-server)  # Try on the simulated robot: a real server
  endif()
  add_test(NAME editor_sim_check_test COMMAND editor_sim_check_test)
  set_tests_properties(editor_sim_check_test PROPERTIES
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen;HOME=${CMAKE_CURRENT_BINARY_DIR}/test-home" TIMEOUT 120 LABELS analysis)
endif()

# Simulator > Refine...: kme refine on the open motion in the dialog, Apply as one undo step (offscreen)
if(KME_BUILD_TESTS AND TARGET kme_editor_sim_check)
  add_executable(editor_refine_test tests/refine_dialog_test.cpp tests/test_util.cpp)
  set_target_properties(editor_refine_test PROPERTIES AUTOMOC ON)
  target_include_directories(editor_refine_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  target_link_libraries(editor_refine_test PRIVATE kme_editor_sim_check kme::testing Qt6::Test)
  target_compile_definitions(editor_refine_test PRIVATE KME_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
                                                        KME_EDITOR_TESTDATA="${CMAKE_CURRENT_SOURCE_DIR}/tests/data")
  add_test(NAME editor_refine_test COMMAND editor_refine_test)
  set_tests_properties(editor_refine_test PROPERTIES
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen;HOME=${CMAKE_CURRENT_BINARY_DIR}/test-home" TIMEOUT 180 LABELS analysis)
endif()
