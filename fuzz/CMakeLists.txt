# libFuzzer targets (clang only; configure a separate build folder with -DG2T_FUZZ=ON, see fuzz/README.md).
# Each links the product code built with -fsanitize=fuzzer-no-link,address,undefined.
foreach(t library library_sealed pgm map_yaml scenario config)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${t} PRIVATE g2t_warnings)
endforeach()
target_link_libraries(fuzz_library PRIVATE g2t_schema)
target_link_libraries(fuzz_library_sealed PRIVATE g2t_schema)
target_include_directories(fuzz_library_sealed PRIVATE ${PROJECT_SOURCE_DIR}/schema/src)  # seal.hpp
target_link_libraries(fuzz_pgm PRIVATE g2t_runtime_io)
target_link_libraries(fuzz_map_yaml PRIVATE g2t_runtime_io)
target_link_libraries(fuzz_scenario PRIVATE g2t_runtime_io)
target_link_libraries(fuzz_config PRIVATE g2t_factory)
