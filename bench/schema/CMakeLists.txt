# Library file I/O: writeLibrary / readLibrary CPU and wall time and the file size for a given library.
add_executable(bench_library_io bench_library_io.cpp)
target_link_libraries(bench_library_io PRIVATE g2t_schema g2t_warnings)
