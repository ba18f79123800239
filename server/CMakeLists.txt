# kme-server: the robot side over the network, on the runtime layer (runtime/: the hardware
# interface, the ideal and sim backends, the control loop). hardware/ = the real-hardware backends,
# one folder each (servo buses, LoLA), and the registry of every backend; viewer/ = the optional
# --view window (GLFW + MuJoCo); dds/ = the optional ROS 2 bridge over DDS (--dds); net/ = TCP sessions, the wire protocol and the kme-server program.
foreach(part dds hardware viewer net)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
