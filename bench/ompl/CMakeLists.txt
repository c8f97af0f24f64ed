# OMPL peer benchmark (issue 6): our lattice planner and OMPL's control planners on the paper scenarios,
# same model / footprint / goal, one program (peer_benchmark; scripts/run_bench.sh runs it).
# OMPL is a benchmark-only dependency (libompl-dev, scripts/setup.sh): only this target links it, never
# the runtime libraries. Without OMPL the target is skipped.
find_package(ompl QUIET)
if(NOT OMPL_FOUND)
  message(STATUS "bench/ompl: OMPL not found (apt-get install libompl-dev); peer_benchmark skipped")
  return()
endif()
if(NOT (TARGET g2t_runtime_io AND TARGET g2t_schema))
  message(STATUS "bench/ompl: needs g2t_runtime_io and g2t_schema; peer_benchmark skipped")
  return()
endif()
message(STATUS "bench/ompl: OMPL ${OMPL_VERSION} found; building peer_benchmark")

# Debian's omplConfig.cmake lists the Boost development symlinks (libboost_serialization.so, ...) that
# libompl-dev does not pull in; libompl.so carries its own run-time dependencies, so drop absent files.
set(G2T_OMPL_LIBS "")
foreach(lib IN LISTS OMPL_LIBRARIES)
  if(NOT IS_ABSOLUTE "${lib}" OR EXISTS "${lib}")
    list(APPEND G2T_OMPL_LIBS "${lib}")
  endif()
endforeach()

add_executable(peer_benchmark peer_benchmark.cpp peer_runs.cpp peer_report.cpp rig_ompl.cpp)
# SYSTEM: OMPL's and Boost's headers are not ours to keep -Wall -Wextra clean.
target_include_directories(peer_benchmark SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(peer_benchmark PRIVATE g2t_runtime g2t_runtime_io g2t_warnings ${G2T_OMPL_LIBS})
target_compile_definitions(peer_benchmark PRIVATE G2T_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
