# Copies KME's interpolation kernel into the executor header, so that the executor stays one
# dependency-free file and computes what libkme and kme-server compute, bit for bit.
#
#   cmake -P tools/sync_executor_kernel.cmake
#
# Each kernel header libkme/include/kme/interpolation/<name>.hpp holds its arithmetic between
# "// kernel:begin <name>" and "// kernel:end <name>"; executor/include/kme/executor.hpp holds the
# same blocks, in this order, between "// kernel:copy begin" and "// kernel:copy end". Edit the
# libkme headers, then run this; executor/tests/kernel_copy_test.cpp fails while they differ.
set(root "${CMAKE_CURRENT_LIST_DIR}/..")
set(names linear cubic minimum_jerk sine spline bezier playhead)

set(blocks "")
foreach(name IN LISTS names)
  file(READ "${root}/libkme/include/kme/interpolation/${name}.hpp" source)
  set(begin_mark "// kernel:begin ${name}\n")
  set(end_mark "// kernel:end ${name}\n")
  string(FIND "${source}" "${begin_mark}" begin)
  string(FIND "${source}" "${end_mark}" end)
  if(begin EQUAL -1 OR end EQUAL -1)
    message(FATAL_ERROR "${name}.hpp: no kernel:begin/end ${name} marks")
  endif()
  string(LENGTH "${end_mark}" end_length)
  math(EXPR length "${end} + ${end_length} - ${begin}")
  string(SUBSTRING "${source}" ${begin} ${length} block)
  string(APPEND blocks "\n${block}")
endforeach()

set(header "${root}/executor/include/kme/executor.hpp")
file(READ "${header}" text)
set(copy_begin "// kernel:copy begin\n")
set(copy_end "// kernel:copy end\n")
string(FIND "${text}" "${copy_begin}" begin)
string(FIND "${text}" "${copy_end}" end)
if(begin EQUAL -1 OR end EQUAL -1)
  message(FATAL_ERROR "executor.hpp: no kernel:copy begin/end marks")
endif()
string(LENGTH "${copy_begin}" begin_length)
math(EXPR head_length "${begin} + ${begin_length}")
string(SUBSTRING "${text}" 0 ${head_length} head)
string(SUBSTRING "${text}" ${end} -1 tail)
set(updated "${head}${blocks}\n${tail}")
if(updated STREQUAL text)
  message(STATUS "executor.hpp: the kernel copy is current")
else()
  file(WRITE "${header}" "${updated}")
  message(STATUS "executor.hpp: kernel copied from libkme/include/kme/interpolation")
endif()
