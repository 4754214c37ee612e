# Tests of cbfnav_solvers: known answers, seeded properties (KKT, agreement with analytic and
# with exhaustive enumeration), Solve()'s re-checks and time limits, bad input, registry and
# options. One binary; every backend runs through the same tests.
cbfnav_add_test(solvers_test
  SOURCES
    active_set_reference.cc
    analytic_qp_solver_test.cc
    backend_configs.cc
    bad_input_test.cc
    known_answer_test.cc
    known_answers.cc
    property_test.cc
    qp_test_support.cc
    rechecks_test.cc
    registry_options_test.cc
  LIBS cbfnav::solvers
  LABELS solvers
  # Ipopt's 10,000 multi-row problems take ~50 s on an idle 2-core machine, several minutes on a
  # loaded one.
  TIMEOUT 900)
