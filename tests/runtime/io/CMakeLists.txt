# Tests of g2t_runtime_io (map/scenario parsers, plan writers). Fixtures are written at run time.
find_package(nlohmann_json 3 REQUIRED)  # the JSON test parses the writer output back
g2t_add_test(test_runtime_io
  SOURCES test_pgm.cpp test_map_loader.cpp test_map_errors.cpp test_paper_scenarios.cpp test_scenario_loader.cpp
          test_plan_json.cpp test_plan_svg.cpp test_reliability_io.cpp
  LIBS g2t_runtime_io nlohmann_json::nlohmann_json)
