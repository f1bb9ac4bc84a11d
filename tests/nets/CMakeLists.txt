ssli_test(ssli_nets_tests DEPS ssli_nets)
