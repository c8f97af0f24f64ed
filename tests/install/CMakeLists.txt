# The installed runtime package works for outside software (find_package(g2t), link g2t::runtime).
add_test(NAME install.consumer_builds_against_installed_runtime
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install.consumer_builds_against_installed_runtime PROPERTIES TIMEOUT 300)
