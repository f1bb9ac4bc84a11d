# study/: experiments on trained models, above solver/ and metrics/: the
# ablation plan, its runs, tables, curves and figures, model evaluation,
# run reports and their SVG plots, context sensitivity.
ssli_library(ssli_study DEPS ssli_solver ssli_metrics ssli_interact ssli_io glog::glog
             nlohmann_json::nlohmann_json)
