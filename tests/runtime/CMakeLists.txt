# Helpers shared by the runtime tests: synthetic library, independent reference search and footprint
# check, heuristic table built by Dijkstra.
add_library(g2t_runtime_testing STATIC synthetic_library.cpp reference.cpp heuristic_table.cpp)
target_link_libraries(g2t_runtime_testing PUBLIC g2t_runtime PRIVATE g2t_warnings)
target_include_directories(g2t_runtime_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

g2t_add_test(test_runtime_core
  SOURCES test_lattice_state.cpp test_primitive_set.cpp test_collision_checker.cpp
  LIBS g2t_runtime g2t_runtime_testing)
g2t_add_test(test_runtime_footprint
  SOURCES test_footprint_runs.cpp test_footprint_raster.cpp test_checker_grid.cpp test_stored_footprints.cpp
    test_stored_bounds.cpp test_samples_on_demand.cpp
  LIBS g2t_runtime g2t_runtime_testing)
# The footprint build's internal pieces (runtime/src/footprint_*.hpp, rasterize.hpp) are tested directly.
target_include_directories(test_runtime_footprint PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src
  ${PROJECT_SOURCE_DIR}/tests/support)  # temp_dir.hpp
g2t_add_test(test_runtime_search
  SOURCES test_heuristic.cpp test_lateral_bound.cpp test_astar.cpp test_yard_bounds.cpp test_yard_heading_bound.cpp
  LIBS g2t_runtime g2t_runtime_testing)
# test_yard_heading_bound reads the internal bound and eroded map (runtime/src) directly.
target_include_directories(test_runtime_search PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
# The threaded heuristic construction (runtime/src/parallel_for.hpp), for the ThreadSanitizer stage.
g2t_threaded_tests(test_runtime_search "LateralBound.SameBoundsForAnyThreadCount")
# Samples read on demand from several threads at once (the per-primitive cache and the HDF5 lock).
g2t_threaded_tests(test_runtime_footprint "SamplesOnDemand.ConcurrentReadsGiveTheSameSamples")

# Planners on several threads sharing one PlanningContext; label `threaded` (the CI's ThreadSanitizer
# stage runs ctest -L threaded).
add_executable(test_runtime_threaded test_threaded.cpp)
target_include_directories(test_runtime_threaded PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)  # untimed.hpp
target_link_libraries(test_runtime_threaded PRIVATE g2t_runtime g2t_runtime_testing g2t_warnings GTest::gtest
  GTest::gtest_main)
gtest_discover_tests(test_runtime_threaded DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS threaded)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/io/CMakeLists.txt)
  add_subdirectory(io)
endif()

if(TARGET g2t_schema)
  g2t_add_test(test_runtime_loader SOURCES test_library_loader.cpp LIBS g2t_runtime g2t_runtime_testing)
endif()
