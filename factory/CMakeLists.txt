# The offline primitive factory: Ipopt, TBB, yaml-cpp, CLI11. Never linked by the runtime.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

# The optimal-control problem of eq. (4) (Ipopt, Hermite-Simpson): target g2t_ocp.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/ocp/CMakeLists.txt)
  add_subdirectory(src/ocp)
endif()

set(G2T_FACTORY_SOURCES src/config.cpp)
foreach(src targets.cpp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${src})
    list(APPEND G2T_FACTORY_SOURCES src/${src})
  endif()
endforeach()
add_library(g2t_factory STATIC ${G2T_FACTORY_SOURCES})
target_include_directories(g2t_factory PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(g2t_factory PUBLIC g2t_model PRIVATE yaml-cpp g2t_warnings)
