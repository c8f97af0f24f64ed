# g2t_runtime: the planning core (lattice state, primitive set, swept-footprint collision checker,
# heuristics, A*). Depends on Eigen, g2t_model and g2t_schema only. Users link g2t::runtime.
add_library(g2t_runtime
  src/lattice_state.cpp
  src/vehicle_state.cpp
  src/library_validation.cpp
  src/primitive_set.cpp
  src/swept_footprint.cpp
  src/footprint_rows.cpp
  src/footprint_raster.cpp
  src/footprint_blocks.cpp
  src/footprint_symmetry.cpp
  src/collision_checker.cpp
  src/heuristic.cpp
  src/obstacle_field.cpp
  src/axle_clearance.cpp
  src/heading_obstacle_bound.cpp
  src/staged_search.cpp
  src/backward_reach.cpp
  src/informed_heuristic.cpp
  src/lateral_bound.cpp
  src/stored_bounds.cpp
  src/lookup_heuristic.cpp
  src/astar.cpp
  src/path.cpp
  src/checker_grid.cpp
  src/planner.cpp)
add_library(g2t::runtime ALIAS g2t_runtime)
set_target_properties(g2t_runtime PROPERTIES EXPORT_NAME runtime)
# include/: the installed API (library loading, context, planner and options, states, grid, path, statuses).
# internal/: the planning internals (search, checker, footprints, heuristics), same g2t/runtime/ paths, seen
# by this project's tests and benchmarks at build time and never installed.
target_include_directories(g2t_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/internal>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(g2t_runtime PUBLIC g2t_model Threads::Threads PRIVATE $<BUILD_INTERFACE:g2t_warnings>)
target_compile_features(g2t_runtime PUBLIC cxx_std_17)
if(TARGET g2t_schema)
  # The file loader needs the HDF5 reader; everything else works from an in-memory schema::Library.
  target_sources(g2t_runtime PRIVATE src/library_loader.cpp)
  target_link_libraries(g2t_runtime PUBLIC g2t_schema)
  target_compile_definitions(g2t_runtime PUBLIC G2T_RUNTIME_HAS_LOADER=1)
else()
  message(STATUS "g2t_runtime: g2t_schema not defined yet; building without loadLibrary()")
  target_include_directories(g2t_runtime PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/schema/include>)
endif()
install(TARGETS g2t_runtime EXPORT g2tTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/io/CMakeLists.txt)
  add_subdirectory(io)
endif()

if(TARGET g2t_runtime_io AND TARGET g2t_schema)
  add_subdirectory(apps)
endif()
