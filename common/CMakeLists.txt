# g2t_common: the one atomic-file writer and the capped whole-file reader (files.hpp), used by the schema
# (libraries), runtime/io (plans, pictures) and the factory (configs, sweep indexes, plots). POSIX only.
add_library(g2t_common STATIC src/files.cpp)
add_library(g2t::common ALIAS g2t_common)
set_target_properties(g2t_common PROPERTIES EXPORT_NAME common)
target_include_directories(g2t_common PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(g2t_common PUBLIC cxx_std_17)
target_link_libraries(g2t_common PRIVATE $<BUILD_INTERFACE:g2t_warnings>)
install(TARGETS g2t_common EXPORT g2tTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
