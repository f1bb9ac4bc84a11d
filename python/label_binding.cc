// ssli.label: SPEC §2-§4 interaction labels of one scene as the table of
// `ssli label --dump_pairs` (interact/pair_table.h), one entry per
// candidate, as numpy columns.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "interact/label_options.h"
#include "interact/scene_labels.h"
#include "io/preprocess.h"
#include "python/binding.h"

namespace ssli::python {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

py::dict Label(const io::Scene& scene, const io::VectorMap* map, const std::string& frame) {
  // As `ssli label` (interact/labeling_collector.h): the SPEC §1 target frame
  // of the preprocessed tensors, exact distances for every candidate (the
  // --dump_pairs setting).
  io::PreprocessOptions preprocess;
  if (!io::ParseFrameMode(frame, &preprocess.frame_mode))
    throw Error("frame must be robust or paper, not '" + frame + "'");
  interact::LabelOptions options;
  options.frame_mode = preprocess.frame_mode;
  options.actor_box = preprocess.actor_box;
  options.exact_far_distances = true;
  io::SceneTensors tensors;
  interact::SceneLabels labels;
  std::string error;
  bool ok;
  {
    py::gil_scoped_release release;
    ok = io::PreprocessScene(scene, map, preprocess, &tensors, &error) &&
         interact::LabelSceneInFrame(scene, map, tensors.frame, options, &labels, &error);
  }
  if (!ok) throw Error(error);

  const py::ssize_t n = static_cast<py::ssize_t>(labels.candidates.size());
  std::vector<std::string> other;
  py::array_t<double> d_min(n), rg(n);
  py::array_t<bool> oncoming(n), kept(n);
  py::array_t<int8_t> cd(n), dm(n), ti(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    const interact::CandidateLabel& c = labels.candidates[i];
    const interact::PretextLabels& l = c.labels;
    other.push_back(scene.tracks[c.track_index].id);
    d_min.mutable_data()[i] = c.d_min_exact ? c.d_min : kNaN;
    oncoming.mutable_data()[i] = c.oncoming;
    kept.mutable_data()[i] = c.kept;
    rg.mutable_data()[i] = l[interact::PretextTask::kRangeGap].valid
                               ? l[interact::PretextTask::kRangeGap].value
                               : kNaN;
    cd.mutable_data()[i] =
        l[interact::PretextTask::kClosestDistance].valid
            ? static_cast<int8_t>(l[interact::PretextTask::kClosestDistance].class_id())
            : int8_t{-1};
    dm.mutable_data()[i] =
        l[interact::PretextTask::kDirectionOfMovement].valid
            ? static_cast<int8_t>(l[interact::PretextTask::kDirectionOfMovement].class_id())
            : int8_t{-1};
    ti.mutable_data()[i] =
        l[interact::PretextTask::kTypeOfInteraction].valid
            ? static_cast<int8_t>(l[interact::PretextTask::kTypeOfInteraction].class_id())
            : int8_t{-1};
  }
  py::dict table;
  table["scene"] = std::vector<std::string>(n, scene.name);
  table["target"] = std::vector<std::string>(n, scene.target().id);
  table["other"] = other;
  table["d_min"] = d_min;
  table["oncoming"] = oncoming;
  table["kept"] = kept;
  table["intent"] = std::vector<std::string>(n, interact::IntentName(labels.intent));
  table["rg"] = rg;
  table["cd"] = cd;
  table["dm"] = dm;
  table["ti"] = ti;
  return table;
}

}  // namespace

void BindLabel(py::module_& m) {
  m.def("label", &Label, py::arg("scene"), py::arg("map") = nullptr, py::arg("frame") = "robust",
        "SPEC §2-§4 labels of every candidate pair (target, other), as the columns of "
        "`ssli label --dump_pairs`: scene, target, other, intent (lists of str), d_min, rg "
        "(float64 metres, NaN where the dump is empty), oncoming, kept (bool), cd, dm, ti "
        "(int8 classes, -1 where the dump is empty). Raises ssli.Error for a scene the command "
        "would skip.");
}

}  // namespace ssli::python
