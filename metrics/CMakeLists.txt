ssli_library(ssli_metrics DEPS ssli_io ssli_interact fcl)
