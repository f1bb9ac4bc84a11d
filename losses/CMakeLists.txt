ssli_library(ssli_losses DEPS ssli_nets ssli_interact)
