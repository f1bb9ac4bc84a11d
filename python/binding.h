// Shared pieces of the `ssli` Python module (python/module.cc): the one
// exception type every C++ failure becomes, numpy views that keep their
// owner alive, and the registration function of each bound concept.
//
// Ownership rule of every array the module returns (docs: python/README.md): an array is either a
// *view* of memory a bound C++ object owns (SceneTensors, SceneBatch, Map centerlines, Scene
// timestamps) or a fresh *copy*. A view holds a reference to its owner, so the owner lives at least
// as long as the array, and is read-only, because the owner is immutable
// (several arrays, a model or another thread may read the same memory).
// `numpy.array(view)` gives a writable copy.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

namespace ssli::python {

namespace py = pybind11;

// Raised (as `ssli.Error`) for bad files, bad arguments and failed calls;
// the message is the one the command line prints after "ssli <command>: ".
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message), message_(message) {}
  const std::string& message() const { return message_; }

 private:
  std::string message_;
};

// A read-only array of `shape` over `data` (C order), keeping `owner`
// alive. `data` may be null only for an empty shape.
template <typename T>
py::array ReadOnlyView(const T* data, const std::vector<py::ssize_t>& shape, py::handle owner) {
  py::array_t<T> array(shape, data, owner);
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return array;
}

// A C-ordered float64 / int array copied from `values` with `shape`.
template <typename T>
py::array_t<T> CopyArray(const std::vector<T>& values, const std::vector<py::ssize_t>& shape) {
  py::array_t<T> array(shape);
  std::copy(values.begin(), values.end(), array.mutable_data());
  return array;
}

void BindScene(py::module_& m);    // read_scene, read_map, Scene, Map
void BindTensors(py::module_& m);  // preprocess, SceneTensors, SceneBatch, CacheReader
void BindLabel(py::module_& m);    // label
void BindMetrics(py::module_& m);  // evaluate (ssli.metrics)
void BindModel(py::module_& m);    // Model

}  // namespace ssli::python
