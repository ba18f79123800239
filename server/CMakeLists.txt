# kme-server: the robot side. core/ = hardware backends + control loop (no sockets);
# net/ = TCP sessions, the wire protocol and the kme-server program.
foreach(part core net)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
