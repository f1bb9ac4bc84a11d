# losses/: one Ceres-style cost functor per loss term (SPEC §6). Ceres for
# ceres::Jet (jet_gradient.h), interact for the label class vocabularies.
ssli_library(ssli_losses DEPS ssli_nets ssli_interact Ceres::ceres glog::glog)
