ssli_test(ssli_io_tests DEPS ssli_io)
