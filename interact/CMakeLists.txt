ssli_library(ssli_interact DEPS ssli_io fcl)
