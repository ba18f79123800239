# benchmarks; `cmake --build <dir> --target bench` runs them and updates docs/benchmarks.md

# bench_executor: Executor::tick against a bare 25-joint interpolation loop
add_executable(bench_executor bench_executor.cpp)
target_link_libraries(bench_executor PRIVATE kme::executor)
target_compile_definitions(bench_executor PRIVATE KME_BENCH_CONFIG="$<CONFIG>")

add_custom_target(bench
  COMMAND bench_executor --write ${CMAKE_SOURCE_DIR}/docs/benchmarks.md
  DEPENDS bench_executor
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
  COMMENT "running bench_executor, updating docs/benchmarks.md"
  USES_TERMINAL)
