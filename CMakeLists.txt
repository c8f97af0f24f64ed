cmake_minimum_required(VERSION 3.18)
# C is enabled because FindHDF5 needs it.
project(g2t VERSION 0.1.0 DESCRIPTION "Lattice motion planning for a general 2-trailer truck" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(G2T_BUILD_FACTORY "Build the primitive factory (needs Ipopt, TBB, yaml-cpp, CLI11)" ON)
option(G2T_BUILD_TESTS "Build the GoogleTest suite (run with ctest)" ON)
option(G2T_BUILD_BENCH "Build the Google Benchmark programs under bench/" ON)
option(G2T_BUILD_SHARED "Build the g2t libraries as shared objects (installed and exported as such)" OFF)
set(BUILD_SHARED_LIBS ${G2T_BUILD_SHARED})

option(G2T_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(G2T_SANITIZE_THREAD "Build everything with ThreadSanitizer (run: ctest -L threaded)" OFF)
option(G2T_FUZZ "Build the libFuzzer targets in fuzz/ (clang; ASan + UBSan)" OFF)

if(G2T_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(G2T_SANITIZE_THREAD)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(G2T_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings for our own code only (not for imported headers).
add_library(g2t_warnings INTERFACE)
target_compile_options(g2t_warnings INTERFACE -Wall -Wextra)

include(GNUInstallDirs)
if(G2T_BUILD_SHARED)
  # Installed libraries find each other, and the installed programs find them, without LD_LIBRARY_PATH.
  set(CMAKE_INSTALL_RPATH "$ORIGIN;$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(ZLIB REQUIRED)  # schema: the CRC-32 of the library seal
find_package(Threads REQUIRED)

# Version of the source tree: recorded in every library's provenance, printed by --version.
execute_process(COMMAND git describe --always --dirty --tags WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  OUTPUT_VARIABLE G2T_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT G2T_GIT_DESCRIBE)
  set(G2T_GIT_DESCRIBE "${PROJECT_VERSION}")
endif()

add_subdirectory(common)
add_subdirectory(model)
add_subdirectory(schema)
add_subdirectory(runtime)
add_subdirectory(refine)
if(G2T_BUILD_FACTORY)
  add_subdirectory(factory)
endif()
if(G2T_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(G2T_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(G2T_FUZZ)
  add_subdirectory(fuzz)
endif()

# The exported package: find_package(g2t) then link g2t::runtime.
include(CMakePackageConfigHelpers)
install(EXPORT g2tTargets NAMESPACE g2t:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/g2t)
configure_package_config_file(cmake/g2tConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/g2tConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/g2t)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/g2tConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/g2tConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/g2tConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/g2t)
