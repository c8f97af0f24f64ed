# The refinement on the paper scenarios and seeded off-lattice variants (needs the paper library at run time).
if(TARGET g2t_refine AND TARGET g2t_runtime_io AND TARGET g2t_schema)
  add_executable(bench_refine bench_refine.cpp)
  target_link_libraries(bench_refine PRIVATE g2t_refine g2t_runtime_io g2t_warnings)
  target_compile_definitions(bench_refine PRIVATE G2T_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
