#include "convert.hpp"

#include "umbra/model/error.hpp"

#include <pybind11/numpy.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace py = pybind11;

namespace umbra::python {

namespace {

std::string member_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string element_path(const std::string& parent, const std::vector<py::ssize_t>& index) {
  std::string out = parent;
  for (py::ssize_t i : index) out += "[" + std::to_string(i) + "]";
  return out;
}

std::string type_name(py::handle value) { return py::str(py::type::handle_of(value).attr("__name__")); }

double finite(double v, const std::string& source, const std::string& path) {
  if (!std::isfinite(v)) throw InputError(source, path, "must be a finite number (got " + std::to_string(v) + ")");
  return v;
}

// Nested JSON arrays from a C-contiguous buffer of `shape`, one dimension per level.
template <class T, class Leaf>
nlohmann::json nest(const T* data, const std::vector<py::ssize_t>& shape, size_t dim, size_t& offset,
                    std::vector<py::ssize_t>& index, const Leaf& leaf) {
  if (dim == shape.size()) return leaf(data[offset++], index);
  nlohmann::json out = nlohmann::json::array();
  out.get_ref<nlohmann::json::array_t&>().reserve(static_cast<size_t>(shape[dim]));
  for (py::ssize_t i = 0; i < shape[dim]; ++i) {
    index.push_back(i);
    out.push_back(nest(data, shape, dim + 1, offset, index, leaf));
    index.pop_back();
  }
  return out;
}

template <class T, class Leaf>
nlohmann::json from_typed_array(py::handle value, const Leaf& leaf) {
  const auto a = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a) throw py::error_already_set();
  std::vector<py::ssize_t> shape(a.shape(), a.shape() + a.ndim());
  std::vector<py::ssize_t> index;
  size_t offset = 0;
  return nest(a.data(), shape, 0, offset, index, leaf);
}

nlohmann::json from_numpy(py::handle value, const std::string& source, const std::string& path) {
  const py::array a = py::array::ensure(value);
  if (!a) throw py::error_already_set();
  const char kind = a.dtype().kind();
  if (kind == 'f') {
    return from_typed_array<double>(a, [&](double v, const std::vector<py::ssize_t>& index) {
      return nlohmann::json(finite(v, source, element_path(path, index)));
    });
  }
  if (kind == 'i') {
    return from_typed_array<std::int64_t>(
        a, [](std::int64_t v, const std::vector<py::ssize_t>&) { return nlohmann::json(v); });
  }
  if (kind == 'u') {
    return from_typed_array<std::uint64_t>(
        a, [](std::uint64_t v, const std::vector<py::ssize_t>&) { return nlohmann::json(v); });
  }
  if (kind == 'b') {
    return from_typed_array<bool>(a, [](bool v, const std::vector<py::ssize_t>&) { return nlohmann::json(v); });
  }
  throw InputError(
      source, path,
      "a numpy array of dtype " + std::string(py::str(a.dtype())) + " cannot be read (use a float or integer dtype)");
}

nlohmann::json convert(py::handle value, const std::string& source, const std::string& path) {
  if (value.is_none()) return nullptr;
  if (PyBool_Check(value.ptr())) return value.ptr() == Py_True;
  if (PyLong_Check(value.ptr())) {
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(value.ptr(), &overflow);
    if (overflow != 0) throw InputError(source, path, "integer does not fit in 64 bits");
    return v;
  }
  if (PyFloat_Check(value.ptr())) return finite(PyFloat_AS_DOUBLE(value.ptr()), source, path);
  if (PyUnicode_Check(value.ptr())) return value.cast<std::string>();
  if (PyDict_Check(value.ptr())) {
    nlohmann::json out = nlohmann::json::object();
    for (auto item : py::reinterpret_borrow<py::dict>(value)) {
      if (!PyUnicode_Check(item.first.ptr())) {
        throw InputError(
            source, path,
            "keys must be strings, not " + type_name(item.first) + " (" + std::string(py::repr(item.first)) + ")");
      }
      const std::string key = item.first.cast<std::string>();
      out[key] = convert(item.second, source, member_path(path, key));
    }
    return out;
  }
  if (PyList_Check(value.ptr()) || PyTuple_Check(value.ptr())) {
    nlohmann::json out = nlohmann::json::array();
    const auto seq = py::reinterpret_borrow<py::sequence>(value);
    const size_t n = seq.size();
    for (size_t i = 0; i < n; ++i) out.push_back(convert(seq[i], source, path + "[" + std::to_string(i) + "]"));
    return out;
  }
  // numpy: arrays, and scalars (np.float64 is a float and handled above; np.int64, np.bool_,
  // np.float32 are not).
  const py::module_ numpy = py::module_::import("numpy");
  if (py::isinstance(value, numpy.attr("ndarray")) || py::isinstance(value, numpy.attr("generic"))) {
    return from_numpy(value, source, path);
  }
  const py::module_ os = py::module_::import("os");
  if (py::isinstance(value, os.attr("PathLike"))) return py::str(os.attr("fspath")(value)).cast<std::string>();
  throw InputError(source, path,
                   "a " + type_name(value) +
                       " cannot be read (use dict, list, str, int, float, bool, None "
                       "or a numpy array)");
}

}  // namespace

nlohmann::json to_json(py::handle value, const std::string& source) { return convert(value, source, ""); }

}  // namespace umbra::python
