# The offline primitive factory: Ipopt, TBB, yaml-cpp, CLI11. Never linked by the runtime.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(nlohmann_json REQUIRED)

# The optimal-control problem of eq. (4) (Ipopt, Hermite-Simpson): target g2t_ocp.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/ocp/CMakeLists.txt)
  add_subdirectory(src/ocp)
endif()

add_library(g2t_factory STATIC
  src/config.cpp
  src/targets.cpp
  src/verify.cpp
  src/assemble.cpp
  src/worker_protocol.cpp
  src/worker_pool.cpp
  src/provenance.cpp
  src/build.cpp
  src/inspect.cpp
  src/plot.cpp
  src/reduction.cpp
  src/heuristic_table.cpp
  src/symmetry_closure.cpp
  src/sweep.cpp
  src/text_file.cpp
  src/library_check.cpp)
target_include_directories(g2t_factory PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(g2t_factory PRIVATE G2T_GIT_DESCRIBE="${G2T_GIT_DESCRIBE}")
target_link_libraries(g2t_factory
  PUBLIC g2t_model g2t_schema g2t_ocp
  PRIVATE g2t_runtime
  PRIVATE g2t_common yaml-cpp nlohmann_json::nlohmann_json TBB::tbb OpenSSL::Crypto PkgConfig::IPOPT ${HDF5_C_LIBRARIES} g2t_warnings)
target_include_directories(g2t_factory PRIVATE ${HDF5_C_INCLUDE_DIRS})

add_executable(lattice-factory apps/lattice_factory.cpp)
target_link_libraries(lattice-factory PRIVATE g2t_factory g2t_common CLI11::CLI11 g2t_warnings)
install(TARGETS lattice-factory RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
