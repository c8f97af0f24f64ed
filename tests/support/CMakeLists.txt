# Test support shared by several suites: the independent plan checker (re-simulation of eq. (1) with its
# own RK4, continuous footprint against the map). Depends on the library data and the vehicle model's
# types only, never on the runtime.
find_package(nlohmann_json REQUIRED)
add_library(g2t_plan_check STATIC plan_check.cpp)
target_link_libraries(g2t_plan_check PUBLIC g2t_schema PRIVATE nlohmann_json::nlohmann_json g2t_warnings)
target_include_directories(g2t_plan_check PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# g2t-check-plans: the checker on whole scenarios (scripts/run_bench.sh runs it on the paper scenarios).
find_package(CLI11 QUIET)
if(TARGET g2t_runtime_io AND TARGET CLI11::CLI11)
  add_executable(g2t-check-plans check_plans.cpp)
  target_link_libraries(g2t-check-plans PRIVATE g2t_plan_check g2t_runtime g2t_runtime_io CLI11::CLI11 g2t_warnings)
endif()
