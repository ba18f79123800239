# kme-example-controller: a robot controller loop that replays a .kme motion with kme::executor.
# builds inside the KME tree (target kme::executor), against an installed KME:
#   cmake -S examples/controller -B /tmp/ctl -DCMAKE_PREFIX_PATH=<prefix> && cmake --build /tmp/ctl
# or on its own, from the header in this tree (no install, no package)
cmake_minimum_required(VERSION 3.16)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(kme_example_controller LANGUAGES CXX)
endif()

add_executable(kme-example-controller main.cpp)
# a C++17 controller, to show the header needs nothing newer
set_target_properties(kme-example-controller PROPERTIES
  CXX_STANDARD 17
  CXX_STANDARD_REQUIRED ON
  CXX_EXTENSIONS OFF)

if(NOT TARGET kme::executor)
  find_package(kme QUIET)  # an installed KME (cmake --install): kme::executor and its options
endif()
if(TARGET kme::executor)
  target_link_libraries(kme-example-controller PRIVATE kme::executor)
else()
  # standalone: point at the directory that holds kme/executor.hpp
  set(KME_EXECUTOR_INCLUDE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../executor/include" CACHE PATH
    "directory containing kme/executor.hpp")
  if(NOT EXISTS "${KME_EXECUTOR_INCLUDE_DIR}/kme/executor.hpp")
    message(FATAL_ERROR "kme/executor.hpp not found under KME_EXECUTOR_INCLUDE_DIR="
      "${KME_EXECUTOR_INCLUDE_DIR}; pass -DKME_EXECUTOR_INCLUDE_DIR=<dir>")
  endif()
  target_include_directories(kme-example-controller PRIVATE "${KME_EXECUTOR_INCLUDE_DIR}")
  # as kme::executor does: no fused multiply-add, to match KME's interpolation bit for bit
  target_compile_options(kme-example-controller PRIVATE
    $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang,AppleClang>:-ffp-contract=off>)
endif()
