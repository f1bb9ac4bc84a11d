ssli_test(ssli_losses_tests DEPS ssli_losses)
