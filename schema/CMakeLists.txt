# g2t_schema: the HDF5 primitive-library format (write + read + validation). HDF5 (C) and Eigen only:
# the runtime links it, so no yaml, Ipopt or TBB here.
add_library(g2t_schema
  src/format_error.cpp
  src/h5_session.cpp
  src/h5_writer.cpp
  src/h5_reader.cpp
  src/layout.cpp
  src/footprint_table.cpp
  src/bound_table.cpp
  src/trajectory_file.cpp
  src/validate_library.cpp
  src/write_library.cpp
  src/read_library.cpp
  src/mapped_floats.cpp
  src/seal.cpp)
add_library(g2t::schema ALIAS g2t_schema)
set_target_properties(g2t_schema PROPERTIES EXPORT_NAME schema)
target_include_directories(g2t_schema PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(g2t_schema PUBLIC cxx_std_17)
# hdf5.h stays out of our public headers, so HDF5 is PRIVATE (exported as link-only for this static library).
if(TARGET HDF5::HDF5)
  target_link_libraries(g2t_schema PUBLIC g2t_model PRIVATE HDF5::HDF5)
else()
  target_include_directories(g2t_schema PRIVATE ${HDF5_C_INCLUDE_DIRS})
  target_link_libraries(g2t_schema PUBLIC g2t_model PRIVATE ${HDF5_C_LIBRARIES})
endif()
# g2t_warnings is build-only (not exported).
target_link_libraries(g2t_schema PRIVATE g2t_common ZLIB::ZLIB $<BUILD_INTERFACE:g2t_warnings>)
install(TARGETS g2t_schema EXPORT g2tTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
