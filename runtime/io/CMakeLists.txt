# g2t_runtime_io: file parsers (ROS map_server maps, scenarios) and plan writers (JSON, SVG) that live beside
# the runtime core, so the core stays free of yaml-cpp and JSON. Linked by the command-line planner only.
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(g2t_runtime_io
  src/yaml_map.cpp
  src/pgm.cpp
  src/map_loader.cpp
  src/scenario_loader.cpp
  src/plan_checks.cpp
  src/plan_json.cpp
  src/svg_builder.cpp
  src/svg_map.cpp
  src/plan_svg.cpp)
add_library(g2t::runtime_io ALIAS g2t_runtime_io)
target_include_directories(g2t_runtime_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  # OccupancyGrid is header-only; taken from the core's headers without linking the core.
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/../include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(g2t_runtime_io
  PUBLIC g2t_model
  PRIVATE g2t_common yaml-cpp nlohmann_json::nlohmann_json $<BUILD_INTERFACE:g2t_warnings>)
target_compile_features(g2t_runtime_io PUBLIC cxx_std_17)
