# Factory post-build steps: primitive reduction and heuristic-table build (targets: 5 s wall on 2 cores).
if(TARGET g2t_runtime_testing)
  add_executable(bench_reduction bench_reduction.cpp)
  target_link_libraries(bench_reduction PRIVATE g2t_factory g2t_schema g2t_runtime_testing g2t_warnings benchmark::benchmark)
else()
  message(STATUS "bench_reduction needs the test helpers (G2T_BUILD_TESTS=ON); skipped")
endif()
