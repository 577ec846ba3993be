#include "convert.hpp"

#include "umbra/model/error.hpp"
#include "umbra/model/shown_size.hpp"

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

Illumination without_cells(const Illumination& result) {
  // Every member but the cells, by name: each structured binding stops compiling when its struct
  // gains a member, so a new one cannot be dropped here unnoticed.
  const auto& [sun_body, sunlit_fraction, panels, faces] = result;
  Illumination out{sun_body, sunlit_fraction, {}, faces};
  out.panels.reserve(panels.size());
  for (const PanelIllumination& p : panels) {
    const auto& [name, area_m2, shadow_area_m2, lit_area_m2, lit_fraction, incidence_rad, cells_u, cells_v, cells,
                 earth_front, earth_back] = p;
    static_cast<void>(cells);
    out.panels.push_back({name, area_m2, shadow_area_m2, lit_area_m2, lit_fraction, incidence_rad, cells_u, cells_v, {},
                          earth_front, earth_back});
  }
  return out;
}

py::array_t<double> to_numpy(const Vec3& v) {
  py::array_t<double> a(3);
  auto m = a.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < 3; ++i) m(i) = v[static_cast<int>(i)];
  return a;
}

py::object to_datetime(const Epoch& t) {
  std::string iso = t.iso8601_utc(6);  // 2026-03-20T12:00:00.000000Z
  if (iso.size() > 19 && iso.compare(17, 2, "60") == 0) iso = iso.substr(0, 17) + "59.999999Z";
  iso.back() = '+';
  iso += "00:00";
  return py::module_::import("datetime").attr("datetime").attr("fromisoformat")(iso);
}

py::dict panel_to_dict(const Panel& panel) {
  py::dict d;
  d["name"] = panel.name;
  d["area_m2"] = shown_size(panel.area_m2());
  d["length_m"] = shown_size(panel.length_m);
  d["width_m"] = shown_size(panel.width_m);
  d["cells_u"] = panel.cells_u;
  d["cells_v"] = panel.cells_v;
  return d;
}

py::object worst_step_to_python(const Scenario& scenario, const WorstStep& worst) {
  if (worst.step < 0) return py::none();
  const SpacecraftConfig& sc = scenario.spacecraft[worst.spacecraft];
  py::dict d;
  d["step"] = worst.step;
  d["spacecraft"] = sc.name;
  d["spacecraft_index"] = worst.spacecraft;
  d["panel"] = sc.spacecraft.panels[worst.panel].name;
  d["panel_index"] = worst.panel;
  d["shadow_fraction"] = worst.shadow_fraction;
  return d;
}

py::dict run_result_to_dict(const Scenario& scenario, const RunResult& result) {
  py::dict d;
  d["method"] = std::string(to_string(result.method));
  d["first_step"] = result.first_step;
  d["steps_done"] = result.steps_done;
  d["steps_total"] = result.steps_total;
  d["solve_seconds"] = result.solve_seconds;
  d["complete"] = result.complete();
  d["worst"] = result.complete() ? worst_step_to_python(scenario, result.worst) : py::object(py::none());
  return d;
}

}  // namespace umbra::python
