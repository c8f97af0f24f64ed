find_package(nlohmann_json REQUIRED)
g2t_add_test(test_factory_config SOURCES test_config.cpp test_targets.cpp LIBS g2t_factory)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ocp/CMakeLists.txt)
  add_subdirectory(ocp)
endif()

g2t_add_test(test_factory_build SOURCES test_build.cpp LIBS g2t_factory g2t_ocp g2t_schema g2t_plan_check)
target_compile_definitions(test_factory_build PRIVATE G2T_FACTORY_EXE="$<TARGET_FILE:lattice-factory>")
add_dependencies(test_factory_build lattice-factory)
g2t_add_test(test_factory_reduction SOURCES test_reduction.cpp test_heuristic_table.cpp LIBS g2t_factory g2t_runtime g2t_runtime_testing)

g2t_add_test(test_factory_sweep SOURCES test_sweep.cpp LIBS g2t_factory nlohmann_json::nlohmann_json)
target_compile_definitions(test_factory_sweep PRIVATE G2T_FACTORY_EXE="$<TARGET_FILE:lattice-factory>")
add_dependencies(test_factory_sweep lattice-factory)

g2t_add_test(test_factory_reliability SOURCES test_reliability.cpp LIBS g2t_factory g2t_schema g2t_runtime ${HDF5_C_LIBRARIES})
target_include_directories(test_factory_reliability PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(test_factory_reliability PRIVATE G2T_FACTORY_EXE="$<TARGET_FILE:lattice-factory>"
  G2T_PLAN_EXE="$<TARGET_FILE:lattice-plan>")
add_dependencies(test_factory_reliability lattice-factory lattice-plan)
# Worker processes under TBB, the threaded reduction and heuristic table (ThreadSanitizer stage).
g2t_threaded_tests(test_factory_build "Build.TinyLatticeSolvesAndIsIndependentOfWorkerCount:Build.CrashingWorkersAreRecordedAndTheRunGoesOn:Build.HangingWorkersTimeOut")
g2t_threaded_tests(test_factory_reduction "Reduction.ReportIndependentOfThreadCount:HeuristicTable.IdenticalForOneAndTwoThreads")

# The paper-scale reduction check on a library CI builds: configs/paper.yaml itself, only with a 10 m
# heuristic table instead of 30 m (the table does not enter the reduction; 30 m costs ~140 s, 10 m ~1 s).
# The config is derived from paper.yaml at test time, so it cannot drift from it; the sed must change
# exactly the two lines or the setup fails. ~20 s build + ~15 s check on 2 cores.
# Not in a sanitizer build (the instrumented factory takes several times as long).
if(NOT G2T_SANITIZE)
set(G2T_PAPER_CI_DIR ${CMAKE_CURRENT_BINARY_DIR}/paper_ci)
add_test(NAME factory.build_paper_ci_library
  COMMAND sh -c "set -e; mkdir -p \"$2\"; rm -f \"$2/paper_ci.h5\"
    sed -e \"s#^vehicle: vehicles/#vehicle: $1/configs/vehicles/#\" -e 's/^\\(  heuristic_radius_m:\\) *30.0/\\1 10.0/' \"$1/configs/paper.yaml\" > \"$2/paper_ci.yaml\"
    [ \"$(diff \"$1/configs/paper.yaml\" \"$2/paper_ci.yaml\" | grep -c '^>')\" = 2 ] || { echo 'paper.yaml changed: update tests/factory/CMakeLists.txt'; exit 1; }
    \"$0\" build \"$2/paper_ci.yaml\" -o \"$2/paper_ci.h5\" -j 2"
    $<TARGET_FILE:lattice-factory> ${PROJECT_SOURCE_DIR} ${G2T_PAPER_CI_DIR})
set_tests_properties(factory.build_paper_ci_library PROPERTIES FIXTURES_SETUP paper_ci_library TIMEOUT 900)
add_test(NAME factory.reduction_matches_reference_on_paper_ci_library
  COMMAND test_factory_reduction --gtest_filter=Reduction.MatchesTheReferenceOnTheLibraryFileOfG2T_LIBRARY)
set_tests_properties(factory.reduction_matches_reference_on_paper_ci_library PROPERTIES
  FIXTURES_REQUIRED paper_ci_library ENVIRONMENT "G2T_LIBRARY=${G2T_PAPER_CI_DIR}/paper_ci.h5" TIMEOUT 600
  FAIL_REGULAR_EXPRESSION "SKIPPED")
# The refinement on the paper maps (tests/refine/test_refine_paper.cpp) with the library CI builds: without
# it those cases skip on a machine that has no paper library (~11 s CPU).
if(TARGET test_refine_paper)
  add_test(NAME refine.paper_maps_on_paper_ci_library COMMAND test_refine_paper)
  set_tests_properties(refine.paper_maps_on_paper_ci_library PROPERTIES
    FIXTURES_REQUIRED paper_ci_library ENVIRONMENT "G2T_LIBRARY=${G2T_PAPER_CI_DIR}/paper_ci.h5" TIMEOUT 900
    FAIL_REGULAR_EXPRESSION "SKIPPED")
endif()
endif()
