# kme-server: the robot side. core/ = hardware backends + control loop (no sockets);
# viewer/ = the optional --view window (GLFW + MuJoCo); net/ = TCP sessions, the wire protocol and
# the kme-server program.
foreach(part core viewer net)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
