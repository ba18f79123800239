# kme_server_viewer: kme-server --view, a window showing the robot the control loop drives (GLFW +
# MuJoCo's own renderer). Optional: without GLFW (Debian: libglfw3-dev) or OpenGL, kme-server is
# built without it and --view says so.
find_package(glfw3 3.3 CONFIG QUIET)
find_package(OpenGL QUIET)
if(NOT TARGET kme_body)
  message(STATUS "server/viewer: built without MuJoCo (KME_WITH_MUJOCO=OFF): kme-server is built without --view")
  return()
endif()
if(NOT glfw3_FOUND OR NOT TARGET OpenGL::GL)
  message(STATUS "server/viewer: GLFW 3 or OpenGL not found (Debian: apt install libglfw3-dev): "
                 "kme-server is built without --view")
  return()
endif()

add_library(kme_server_viewer STATIC src/viewer.cpp)
add_library(kme::server_viewer ALIAS kme_server_viewer)
target_include_directories(kme_server_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kme_server_viewer PUBLIC kme::runtime PRIVATE glfw OpenGL::GL kme::body)
target_compile_features(kme_server_viewer PUBLIC cxx_std_20)
# programs linking it know they have the viewer
target_compile_definitions(kme_server_viewer PUBLIC KME_HAVE_VIEWER=1)
