# g2t_ocp: the optimal-control problem of eq. (4), Hermite-Simpson collocation solved by Ipopt (MUMPS).
add_library(g2t_ocp STATIC
  control.cpp
  initial_guess.cpp
  ipopt_problem.cpp
  sample_dynamics.cpp
  solve.cpp
  transcription.cpp
  validate.cpp)
target_include_directories(g2t_ocp PUBLIC ${PROJECT_SOURCE_DIR}/factory/include)
# Ipopt is PUBLIC because ipopt_problem.hpp (used by tests) includes its headers.
target_link_libraries(g2t_ocp PUBLIC g2t_model PkgConfig::IPOPT PRIVATE g2t_warnings)
