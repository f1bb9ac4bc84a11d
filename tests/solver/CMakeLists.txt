ssli_test(ssli_solver_tests DEPS ssli_solver ssli_tools)
