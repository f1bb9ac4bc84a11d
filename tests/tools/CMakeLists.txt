ssli_test(ssli_tools_tests DEPS ssli_tools)
