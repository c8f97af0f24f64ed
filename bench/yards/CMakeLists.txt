# bench/yards: the seeded yard generator (issue 15) and the cluttered-yard benchmark.
if(TARGET g2t_runtime_io AND TARGET g2t_schema)
  add_library(g2t_yards STATIC yard_generator.cpp)
  target_link_libraries(g2t_yards PUBLIC g2t_runtime PRIVATE g2t_runtime_io g2t_common g2t_warnings)
  target_include_directories(g2t_yards PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  add_executable(bench_yards bench_yards.cpp)
  target_link_libraries(bench_yards PRIVATE g2t_yards g2t_runtime g2t_runtime_io g2t_warnings)
  target_compile_definitions(bench_yards PRIVATE G2T_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_executable(yard_diagnose yard_diagnose.cpp)
  target_link_libraries(yard_diagnose PRIVATE g2t_yards g2t_runtime g2t_warnings)
  # It reads the heading-aware obstacle bound (runtime/src/heading_obstacle_bound.hpp) directly.
  target_include_directories(yard_diagnose PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
endif()
