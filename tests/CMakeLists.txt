# GoogleTest suites, one folder per part of the product. Run with ctest.
find_package(GTest REQUIRED)
include(GoogleTest)

# g2t_add_test(NAME SOURCES a.cpp b.cpp LIBS lib1 lib2 [FIXTURES fixture...])
# FIXTURES: ctest fixtures every test of the executable requires (FIXTURES_REQUIRED), e.g. a library built
# once by a setup test, so that `ctest -R` subsets and `ctest -j` still run the setup first.
# Under ASan, LeakSanitizer ignores the blocks libhdf5 itself leaks on damaged files (cmake/lsan_libhdf5.supp).
set(G2T_TEST_PROPERTIES TIMEOUT 600)
if(G2T_SANITIZE)
  list(APPEND G2T_TEST_PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/cmake/lsan_libhdf5.supp")
endif()

function(g2t_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;FIXTURES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} g2t_warnings GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    G2T_SOURCE_DIR="${PROJECT_SOURCE_DIR}" G2T_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)  # temp_dir.hpp
  if(T_FIXTURES)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${G2T_TEST_PROPERTIES} FIXTURES_REQUIRED "${T_FIXTURES}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${G2T_TEST_PROPERTIES})
  endif()
endfunction()

# g2t_threaded_tests(TARGET "Suite.Case:Suite.Other") registers those cases once more as one ctest test
# labelled `threaded`, which the ThreadSanitizer stage of .ci/run runs (ctest -L threaded in build-tsan/).
function(g2t_threaded_tests target filter)
  add_test(NAME threaded.${target} COMMAND ${target} --gtest_filter=${filter})
  set_tests_properties(threaded.${target} PROPERTIES LABELS threaded TIMEOUT 1800)
endfunction()

foreach(part support common model schema runtime refine factory e2e install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    if((part STREQUAL "factory" OR part STREQUAL "e2e") AND NOT G2T_BUILD_FACTORY)
      continue()
    endif()
    # A sanitizer build installs instrumented libraries that an uninstrumented consumer cannot link.
    if(part STREQUAL "install" AND (G2T_SANITIZE OR G2T_SANITIZE_THREAD))
      continue()
    endif()
    # The end-to-end tests build a real library and re-simulate every plan: minutes in the Release build,
    # several times that instrumented; the sanitizer build's suite covers the same code in smaller tests.
    if(part STREQUAL "e2e" AND G2T_SANITIZE)
      continue()
    endif()
    add_subdirectory(${part})
  endif()
endforeach()
