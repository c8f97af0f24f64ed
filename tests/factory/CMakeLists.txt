g2t_add_test(test_factory_config SOURCES test_config.cpp test_targets.cpp LIBS g2t_factory)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ocp/CMakeLists.txt)
  add_subdirectory(ocp)
endif()
