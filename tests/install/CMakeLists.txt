# The installed package works for outside software: find_package(g2t [COMPONENTS io]), link g2t::runtime
# (and g2t::io); the consumers plan a scenario end to end and must print what the build tree's lattice-plan
# finds for it.
add_executable(install_test_library write_library.cpp)
target_link_libraries(install_test_library PRIVATE g2t_runtime g2t_runtime_testing g2t_schema g2t_warnings)
add_test(NAME install.consumer_builds_against_installed_runtime
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          $<TARGET_FILE:install_test_library> $<TARGET_FILE:lattice-plan>)
set_tests_properties(install.consumer_builds_against_installed_runtime PROPERTIES TIMEOUT 300)
