// The `ssli._ssli` extension module: the C++ libraries' high-level calls
// for Python (python/ssli/__init__.py is the public face). Every C++
// failure arrives as ssli.Error carrying the message the command line
// prints; long calls release the GIL.
#include <exception>
#include <string>

#include "python/binding.h"

PYBIND11_MODULE(_ssli, m) {
  m.doc() = "ssli's C++ core (use the `ssli` package)";
  namespace py = ssli::python::py;
  // The message goes over whole: it may hold bytes of a bad file, NULs
  // included (what() would cut it there), and invalid UTF-8 (escaped).
  static py::exception<ssli::python::Error> error(m, "Error", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr raised) {
    try {
      if (raised) std::rethrow_exception(raised);
    } catch (const ssli::python::Error& e) {
      const std::string& message = e.message();
      PyObject* text = PyUnicode_DecodeUTF8(message.data(), static_cast<Py_ssize_t>(message.size()),
                                            "backslashreplace");
      PyErr_SetObject(error.ptr(), text);
      Py_XDECREF(text);
    }
  });
  ssli::python::BindScene(m);
  ssli::python::BindTensors(m);
  ssli::python::BindLabel(m);
  ssli::python::BindMetrics(m);
  ssli::python::BindModel(m);
}
