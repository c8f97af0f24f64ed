# g2t_runtime_io: file parsers (ROS map_server maps, scenarios) and plan writers (JSON, SVG) that live beside
# the runtime core, so the core stays free of yaml-cpp and JSON. Installed as the package component `io`:
# find_package(g2t COMPONENTS io), link g2t::io (brings yaml-cpp and nlohmann_json; g2t::runtime alone does not).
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
add_library(g2t::io ALIAS g2t_runtime_io)
set_target_properties(g2t_runtime_io PROPERTIES EXPORT_NAME io)
target_include_directories(g2t_runtime_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  # OccupancyGrid is header-only; taken from the core's headers without linking the core.
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/../include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(g2t_runtime_io
  PUBLIC g2t_model
  PRIVATE g2t_common yaml-cpp nlohmann_json::nlohmann_json $<BUILD_INTERFACE:g2t_warnings>)
target_compile_features(g2t_runtime_io PUBLIC cxx_std_17)
install(TARGETS g2t_runtime_io EXPORT g2tIoTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT g2tIoTargets NAMESPACE g2t:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/g2t)
