# Tests of the primitive-library format. The corrupt-file helpers use raw HDF5 calls.
if(TARGET HDF5::HDF5)
  set(G2T_TEST_HDF5 HDF5::HDF5)
else()
  set(G2T_TEST_HDF5 ${HDF5_C_LIBRARIES})
endif()
g2t_add_test(test_schema
  SOURCES synthetic_library.cpp raw_hdf5.cpp test_roundtrip.cpp test_determinism.cpp test_atomic_write.cpp
          test_rejection.cpp test_layout.cpp test_replacement.cpp test_checksummed_format.cpp
  LIBS g2t_schema ${G2T_TEST_HDF5})
if(NOT TARGET HDF5::HDF5)
  target_include_directories(test_schema PRIVATE ${HDF5_C_INCLUDE_DIRS})
endif()
