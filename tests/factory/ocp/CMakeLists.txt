g2t_add_test(test_ocp
  SOURCES test_derivatives.cpp test_solve.cpp test_arguments.cpp
  LIBS g2t_ocp)
