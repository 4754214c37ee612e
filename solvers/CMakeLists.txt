# QP backends for the CBF safety filter. Knows nothing of drones.
# A backend is one header under include/cbfnav/solvers/, its sources below, and one line in the
# table of src/qp_solver_registry.cc. Ipopt and NLopt stay private: no public header includes them.
cbfnav_add_library(solvers
  SOURCES
    src/qp_solver.cc
    src/qp_solver_registry.cc
    src/qp_feasibility.cc
    src/qp_optimality.cc
    src/cycle_clock.cc
    src/option_reader.cc
    src/analytic_qp_solver.cc
    src/dual_active_set.cc
    src/ipopt_qp_solver.cc
    src/ipopt_qp_tnlp.cc
    src/nlopt_qp_solver.cc
  PUBLIC_LIBS cbfnav::frames Eigen3::Eigen
  PRIVATE_LIBS PkgConfig::IPOPT NLopt::nlopt)
