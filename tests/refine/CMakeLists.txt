# Tests of g2t_refine. The internal pieces (refine/src) are tested directly.
if(TARGET g2t_refine)
  g2t_add_test(test_refine_internals SOURCES test_transcription.cpp LIBS g2t_refine)
  target_include_directories(test_refine_internals PRIVATE ${PROJECT_SOURCE_DIR}/refine/src)
endif()
if(TARGET g2t_refine AND TARGET g2t_runtime_io AND TARGET g2t_schema)
  g2t_add_test(test_refine_paper SOURCES test_refine_paper.cpp LIBS g2t_refine g2t_runtime_io)
endif()
