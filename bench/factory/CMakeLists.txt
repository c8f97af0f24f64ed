# Factory post-build steps: primitive reduction and heuristic-table build (targets: 5 s wall on 2 cores).
if(TARGET g2t_runtime_testing)
  add_executable(bench_reduction bench_reduction.cpp)
  target_link_libraries(bench_reduction PRIVATE g2t_factory g2t_schema g2t_runtime_testing g2t_warnings benchmark::benchmark)
else()
  message(STATUS "bench_reduction needs the test helpers (G2T_BUILD_TESTS=ON); skipped")
endif()

# End-to-end factory speed-up with 1 and N workers beside a pure compute loop's (the machine's ceiling).
add_executable(factory_speedup factory_speedup.cpp)
target_link_libraries(factory_speedup PRIVATE g2t_factory g2t_warnings)
target_compile_definitions(factory_speedup PRIVATE G2T_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  G2T_FACTORY_EXE="$<TARGET_FILE:lattice-factory>")
add_dependencies(factory_speedup lattice-factory)

# One OCP solve for typical transitions (Google Benchmark).
add_executable(bench_ocp bench_ocp.cpp)
target_link_libraries(bench_ocp PRIVATE g2t_ocp g2t_warnings benchmark::benchmark)

# The heuristic table of a library file rebuilt and compared bit for bit with the stored one.
add_executable(bench_heuristic_table bench_heuristic_table.cpp)
target_link_libraries(bench_heuristic_table PRIVATE g2t_factory g2t_schema g2t_warnings)
