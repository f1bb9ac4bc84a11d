# Data generation: SUMO FCD -> Argoverse CSV scenes + vector-map XML.
ssli_library(ssli_tools DEPS ssli_io)
