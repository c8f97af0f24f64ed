# Tests of g2t_refine. The internal pieces (refine/src) are tested directly.
if(TARGET g2t_refine)
  g2t_add_test(test_refine_internals SOURCES test_transcription.cpp test_kkt_solver.cpp test_interior_point.cpp test_shooting.cpp LIBS g2t_refine)
  target_include_directories(test_refine_internals PRIVATE ${PROJECT_SOURCE_DIR}/refine/src)
endif()
if(TARGET g2t_refine AND TARGET g2t_runtime_io AND TARGET g2t_schema)
  g2t_add_test(test_refine_paper SOURCES test_refine_paper.cpp LIBS g2t_refine g2t_runtime_io)
endif()
# CI variant on a library the test builds itself (needs the factory for that, not the refine component).
if(TARGET g2t_refine AND TARGET g2t_factory AND TARGET lattice-factory)
  g2t_add_test(test_refine_tiny SOURCES test_refine_tiny.cpp LIBS g2t_refine g2t_factory)
  target_compile_definitions(test_refine_tiny PRIVATE G2T_FACTORY_EXE="$<TARGET_FILE:lattice-factory>")
  add_dependencies(test_refine_tiny lattice-factory)
endif()
