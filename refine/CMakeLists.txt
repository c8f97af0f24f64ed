# g2t_refine: optimal-control refinement of lattice plans (off-lattice start, exact goal). A sparse
# interior-point method whose KKT systems are factored by SuiteSparse LDL on SuiteSparse AMD's order. Links
# g2t::runtime and SuiteSparse LDL + AMD only (not the factory, not Ipopt); vehicle software that does not refine keeps
# the runtime's Eigen + HDF5. Users: find_package(g2t COMPONENTS refine), link g2t::refine.
find_path(G2T_LDL_INCLUDE_DIR ldl.h PATH_SUFFIXES suitesparse)
find_path(G2T_AMD_INCLUDE_DIR amd.h PATH_SUFFIXES suitesparse)
find_library(G2T_LDL_LIBRARY ldl)
find_library(G2T_AMD_LIBRARY amd)
find_library(G2T_SUITESPARSECONFIG_LIBRARY suitesparseconfig)
foreach(var G2T_LDL_INCLUDE_DIR G2T_AMD_INCLUDE_DIR G2T_LDL_LIBRARY G2T_AMD_LIBRARY G2T_SUITESPARSECONFIG_LIBRARY)
  if(NOT ${var})
    message(FATAL_ERROR "g2t refine: ${var} not found - SuiteSparse LDL, AMD and SuiteSparse_config (ldl.h, amd.h, "
                        "libldl, libamd, libsuitesparseconfig) are required; install libsuitesparse-dev "
                        "(scripts/setup.sh) or set ${var}")
  endif()
endforeach()

add_library(g2t_refine
  src/footprint_check.cpp
  src/interior_point.cpp
  src/kkt_solver.cpp
  src/transcription.cpp
  src/warm_start.cpp
  src/shooting.cpp
  src/refiner.cpp)
add_library(g2t::refine ALIAS g2t_refine)
set_target_properties(g2t_refine PROPERTIES EXPORT_NAME refine)
target_include_directories(g2t_refine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(g2t_refine PRIVATE ${G2T_LDL_INCLUDE_DIR} ${G2T_AMD_INCLUDE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(g2t_refine PUBLIC g2t_runtime
  PRIVATE ${G2T_LDL_LIBRARY} ${G2T_AMD_LIBRARY} ${G2T_SUITESPARSECONFIG_LIBRARY} $<BUILD_INTERFACE:g2t_warnings>)
target_compile_features(g2t_refine PUBLIC cxx_std_17)
install(TARGETS g2t_refine EXPORT g2tTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
