g2t_add_test(test_model SOURCES test_equilibrium.cpp test_kinematics.cpp test_body_poses.cpp test_lattice.cpp
  LIBS g2t_model)
