# Data generation: SUMO networks, demand and runs driven from C++; FCD ->
# Argoverse CSV scenes; SUMO .net.xml -> Argoverse vector-map XML.
ssli_library(ssli_tools DEPS ssli_io pugixml::pugixml nlohmann_json::nlohmann_json glog::glog
             Threads::Threads)
