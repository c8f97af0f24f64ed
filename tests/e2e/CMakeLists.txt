# End to end: a small real library built by lattice-factory (tests/data/e2e_factory.yaml, ~20 s on 2
# cores) once per ctest run (fixture e2e_library), planned with through the Planner API and the
# lattice-plan program, every plan judged by the independent checker (tests/support/plan_check.hpp).
set(G2T_E2E_LIBRARY ${CMAKE_CURRENT_BINARY_DIR}/e2e.h5)
add_test(NAME e2e.build_library
  COMMAND sh -c "rm -f \"$1\" && \"$0\" build \"$2\" -o \"$1\" -j 2"
          $<TARGET_FILE:lattice-factory> ${G2T_E2E_LIBRARY} ${PROJECT_SOURCE_DIR}/tests/data/e2e_factory.yaml)
set_tests_properties(e2e.build_library PROPERTIES FIXTURES_SETUP e2e_library TIMEOUT 600)

g2t_add_test(test_e2e SOURCES test_e2e.cpp test_footprint_bound.cpp scenario_maps.cpp
  LIBS g2t_runtime g2t_runtime_io g2t_plan_check FIXTURES e2e_library)
target_compile_definitions(test_e2e PRIVATE G2T_E2E_LIBRARY="${G2T_E2E_LIBRARY}"
  G2T_LATTICE_PLAN_EXE="$<TARGET_FILE:lattice-plan>")
add_dependencies(test_e2e lattice-plan lattice-factory)
