# lattice-plan: the command-line planner (runtime core + file parsers and writers).
find_package(CLI11 REQUIRED)
add_executable(lattice-plan lattice_plan.cpp)
target_link_libraries(lattice-plan PRIVATE g2t_runtime g2t_refine g2t_runtime_io g2t_common CLI11::CLI11 g2t_warnings)
target_compile_definitions(lattice-plan PRIVATE G2T_VERSION="${G2T_GIT_DESCRIBE}")
install(TARGETS lattice-plan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
