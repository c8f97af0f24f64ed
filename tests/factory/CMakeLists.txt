find_package(nlohmann_json REQUIRED)
g2t_add_test(test_factory_config SOURCES test_config.cpp test_targets.cpp LIBS g2t_factory)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ocp/CMakeLists.txt)
  add_subdirectory(ocp)
endif()

g2t_add_test(test_factory_build SOURCES test_build.cpp LIBS g2t_factory g2t_ocp g2t_schema)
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
