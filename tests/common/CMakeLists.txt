g2t_add_test(test_common SOURCES test_files.cpp LIBS g2t_common)
