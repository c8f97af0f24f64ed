# The vehicle model and lattice geometry: header-only, Eigen only. Shared by factory and runtime.
add_library(g2t_model INTERFACE)
add_library(g2t::model ALIAS g2t_model)
set_target_properties(g2t_model PROPERTIES EXPORT_NAME model)
target_include_directories(g2t_model INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(g2t_model INTERFACE Eigen3::Eigen)
target_compile_features(g2t_model INTERFACE cxx_std_17)
install(TARGETS g2t_model EXPORT g2tTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
