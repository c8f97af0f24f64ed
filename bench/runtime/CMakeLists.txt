# Runtime micro-benchmarks on the synthetic test library (tests/runtime), so they need no library file.
if(TARGET g2t_runtime_testing)
  add_executable(bench_runtime bench_runtime.cpp)
  target_link_libraries(bench_runtime PRIVATE g2t_runtime g2t_runtime_testing g2t_warnings benchmark::benchmark)
  if(TARGET g2t_runtime_io AND TARGET g2t_schema)
    # One motionFree on the paper maps with the paper library (skipped at run time when it is absent).
    target_link_libraries(bench_runtime PRIVATE g2t_runtime_io)
    target_compile_definitions(bench_runtime PRIVATE G2T_BENCH_PAPER_MAPS=1 G2T_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
else()
  message(STATUS "bench_runtime needs the test helpers (G2T_BUILD_TESTS=ON); skipped")
endif()

# The paper's scenarios with the real library (G2T_LIBRARY or /work/libs/paper.h5; skips when absent).
if(TARGET g2t_runtime_io AND TARGET g2t_schema)
  add_executable(bench_paper_scenarios bench_paper_scenarios.cpp)
  target_link_libraries(bench_paper_scenarios PRIVATE g2t_runtime g2t_runtime_io g2t_warnings benchmark::benchmark)
  target_compile_definitions(bench_paper_scenarios PRIVATE G2T_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The runtime as vehicle software sees it: fresh-map vs repeated plans at several resolutions and origin
# offsets, plans per second on 1 and 2 threads sharing one context, memory (paper library; skips without).
if(TARGET g2t_runtime_io AND TARGET g2t_schema)
  add_executable(bench_context bench_context.cpp)
  target_link_libraries(bench_context PRIVATE g2t_runtime g2t_runtime_io g2t_warnings Threads::Threads)
  target_compile_definitions(bench_context PRIVATE G2T_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
