# QP backends for the CBF safety filter. Knows nothing of drones.
cbfnav_add_library(solvers
  SOURCES
    src/qp_solver.cc
    src/qp_solver_registry.cc
  PUBLIC_LIBS Eigen3::Eigen)
