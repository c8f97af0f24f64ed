# Runtime micro-benchmarks on the synthetic test library (tests/runtime), so they need no library file.
if(TARGET g2t_runtime_testing)
  add_executable(bench_runtime bench_runtime.cpp)
  target_link_libraries(bench_runtime PRIVATE g2t_runtime g2t_runtime_testing g2t_warnings benchmark::benchmark)
else()
  message(STATUS "bench_runtime needs the test helpers (G2T_BUILD_TESTS=ON); skipped")
endif()
