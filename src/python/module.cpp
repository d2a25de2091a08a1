// The Python module `topomatch`: exceptions, conversions, meshes and models.
// Everything calls the API (api/api.h); docs/python.md is the reference.

#include <pybind11/stl.h>

#include <fmt/format.h>

#include <limits>

#include "common/error.h"
#include "common/version.h"
#include "python/convert.h"

namespace topomatch::python {

namespace {

py::handle error_type, input_error_type, database_error_type;

void register_exceptions(py::module_& m) {
  auto make = [&](const char* name, py::handle bases, const char* doc) {
    PyObject* type = PyErr_NewExceptionWithDoc(fmt::format("topomatch.{}", name).c_str(), doc, bases.ptr(), nullptr);
    if (!type) throw py::error_already_set();
    m.add_object(name, py::handle(type));
    return py::handle(type);
  };
  error_type = make("Error", PyExc_Exception, "Base of every error topomatch raises on purpose.");
  input_error_type = make("InputError", py::make_tuple(error_type, py::handle(PyExc_ValueError)).release(),
                          "A file, array or option the caller supplied is unusable; the message names it.");
  database_error_type = make("DatabaseError", py::make_tuple(error_type, py::handle(PyExc_RuntimeError)).release(),
                             "A database could not be opened, read or written.");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input_error_type.ptr(), e.what());
    } catch (const DatabaseError& e) {
      PyErr_SetString(database_error_type.ptr(), e.what());
    } catch (const Error& e) {
      PyErr_SetString(error_type.ptr(), e.what());
    }
  });
}

std::string shape_text(const py::array& a) {
  std::string text;
  for (py::ssize_t d = 0; d < a.ndim(); ++d) text += (d ? ", " : "") + std::to_string(a.shape(d));
  return "(" + text + (a.ndim() == 1 ? ",)" : ")");
}

struct Arrays {
  std::vector<double> xyz;
  std::vector<std::uint32_t> triangles;
};

Arrays arrays_of(const py::object& vertices, const py::object& faces) {
  const py::array v = py::array::ensure(vertices), f = py::array::ensure(faces);
  if (!v || !f) throw InputError("mesh arrays: V and F must be array-like");
  const char vk = v.dtype().kind(), fk = f.dtype().kind();
  if (v.ndim() != 2 || v.shape(1) != 3 || (vk != 'f' && vk != 'i' && vk != 'u'))
    throw InputError(fmt::format("mesh arrays: V must be numbers of shape (n, 3), got shape {}", shape_text(v)));
  if (f.ndim() != 2 || f.shape(1) != 3 || (fk != 'i' && fk != 'u' && f.size() > 0))
    throw InputError(fmt::format("mesh arrays: F must be integers of shape (m, 3), got shape {}", shape_text(f)));
  Arrays out;
  const auto vd = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(v);
  out.xyz.assign(vd.data(), vd.data() + vd.size());
  const auto fd = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(f);
  out.triangles.reserve(fd.size());
  for (py::ssize_t i = 0; i < fd.size(); ++i) {
    const std::int64_t x = fd.data()[i];
    if (x < 0 || x > std::numeric_limits<std::uint32_t>::max())
      throw InputError(fmt::format("mesh arrays: triangle {} names vertex {} of {}", i / 3, x, v.shape(0)));
    out.triangles.push_back(static_cast<std::uint32_t>(x));
  }
  return out;
}

bool is_mesh_tuple(const py::handle& value) {
  return (py::isinstance<py::tuple>(value) || py::isinstance<py::list>(value)) && py::len(value) == 2;
}

PipelineResult build(const py::object& mesh, const py::object& faces, const PipelineOptions& pipeline) {
  if (is_path(mesh)) {
    const std::string path = path_of(mesh);
    py::gil_scoped_release release;
    return api::build_model(path, pipeline);
  }
  const Arrays a =
      faces.is_none() && is_mesh_tuple(mesh) ? arrays_of(mesh[py::int_(0)], mesh[py::int_(1)]) : arrays_of(mesh, faces);
  py::gil_scoped_release release;
  return api::build_model(a.xyz, a.triangles, pipeline);
}

void register_model(py::module_& m) {
  py::class_<PipelineResult>(m, "Model", "An MRG with the cleaned and resampled mesh it describes.")
      .def_readonly("mrg", &PipelineResult::mrg)
      .def_property_readonly(
          "mesh", [](const PipelineResult& r) { return mesh_arrays(r.mesh); },
          "(V, F) of the cleaned and resampled mesh (what Mrg.mu_n and parts index)")
      .def_property_readonly(
          "times", [](const PipelineResult& r) { return from_json(api::to_json(r.times)); }, "Milliseconds per stage");
  m.def(
      "build_model",
      [](const py::object& mesh, const py::object& faces, const py::object& options, const py::kwargs& kwargs) {
        return build(mesh, faces, configuration_of(options, kwargs).pipeline);
      },
      py::arg("mesh"), py::arg("faces") = py::none(), py::arg("options") = py::none(),
      "The Model of a mesh file, of (V, F), or of V and F given apart; options as build_mrg.");
  m.def(
      "build_mrg",
      [](const py::object& mesh, const py::object& faces, const py::object& options, const py::kwargs& kwargs) {
        return build(mesh, faces, configuration_of(options, kwargs).pipeline).mrg;
      },
      py::arg("mesh"), py::arg("faces") = py::none(), py::arg("options") = py::none(),
      "The MRG of a mesh file, of (V, F), or of V and F given apart, built with the preset `preset` "
      "(default 'topomatch') and the MRG settings given in `options` or as keywords (rnum, base_radius_factor, "
      "resample, resample_factor, shortcut_edges, denoise, fill_holes, area_bins, max_resampled_vertices).");
  m.def(
      "load_model",
      [](const py::object& path, const py::object& options, const py::kwargs& kwargs) {
        const PipelineOptions pipeline = configuration_of(options, kwargs).pipeline;
        const std::string p = path_of(path);
        py::gil_scoped_release release;
        return api::load_model(p, pipeline);
      },
      py::arg("path"), py::arg("options") = py::none(),
      "The MRG of a path as the command line reads it: an MRG file is read, a mesh is built.");
  m.def(
      "load_mesh",
      [](const py::object& path) {
        const std::string p = path_of(path);
        TriMesh mesh;
        {
          py::gil_scoped_release release;
          mesh = api::read_mesh(p);
        }
        return mesh_arrays(mesh);
      },
      py::arg("path"), "(V float64 (n, 3), F uint32 (m, 3)) of a mesh file, as read (before cleaning).");
}

}  // namespace

// ---------------------------------------------------------------- conversions

nlohmann::json to_json(py::handle value) {
  if (value.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  if (py::isinstance<py::int_>(value)) return value.cast<std::int64_t>();
  if (py::isinstance<py::float_>(value)) return value.cast<double>();
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::dict>(value)) {
    nlohmann::json out = nlohmann::json::object();
    for (auto [k, v] : value.cast<py::dict>()) out[py::str(k).cast<std::string>()] = to_json(v);
    return out;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    nlohmann::json out = nlohmann::json::array();
    for (py::handle v : value) out.push_back(to_json(v));
    return out;
  }
  if (py::isinstance<py::array>(value) && value.cast<py::array>().ndim() == 0) {  // numpy scalar arrays
    return to_json(value.attr("item")());
  }
  if (py::hasattr(value, "dtype") && py::hasattr(value, "item")) return to_json(value.attr("item")());
  throw py::type_error(fmt::format("cannot use a {} as a setting", py::str(value.get_type()).cast<std::string>()));
}

py::object from_json(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(value.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(value.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(value.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(value.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(value.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const auto& v : value) out.append(from_json(v));
      return out;
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (const auto& [k, v] : value.items()) out[py::str(k)] = from_json(v);
      return out;
    }
    default:
      return py::none();
  }
}

Configuration configuration_of(const py::object& options, const py::kwargs& kwargs) {
  nlohmann::json settings = nlohmann::json::object();
  if (!options.is_none()) {
    if (!py::isinstance<py::dict>(options)) throw py::type_error("options must be a dict or None");
    settings = to_json(options);
  }
  for (auto [k, v] : kwargs) settings[py::str(k).cast<std::string>()] = to_json(v);
  return api::configuration_from_json(settings);
}

TriMesh mesh_of(const py::object& vertices, const py::object& faces) {
  const Arrays a = arrays_of(vertices, faces);
  return api::mesh_from_arrays(a.xyz, a.triangles);
}

py::tuple mesh_arrays(const TriMesh& mesh) {
  py::array_t<double> v({static_cast<py::ssize_t>(mesh.vertex_count()), py::ssize_t{3}});
  py::array_t<std::uint32_t> f({static_cast<py::ssize_t>(mesh.triangle_count()), py::ssize_t{3}});
  double* vd = v.mutable_data();
  for (const Vec3& p : mesh.positions)
    for (double c : p) *vd++ = c;
  std::uint32_t* fd = f.mutable_data();
  for (const Triangle& t : mesh.triangles)
    for (std::uint32_t i : t) *fd++ = i;
  return py::make_tuple(v, f);
}

bool is_path(const py::handle& value) {
  static const py::object path_like = py::module_::import("os").attr("PathLike");
  return py::isinstance<py::str>(value) || py::isinstance(value, path_like);
}

std::string path_of(const py::handle& value) {
  if (!is_path(value)) throw py::type_error("expected a path (str or os.PathLike)");
  return py::str(py::module_::import("os").attr("fspath")(value)).cast<std::string>();
}

Mrg model_of(const py::object& model, const PipelineOptions& pipeline) {
  if (py::isinstance<Mrg>(model)) return model.cast<Mrg>();
  if (py::isinstance<PipelineResult>(model)) return model.cast<const PipelineResult&>().mrg;
  if (is_path(model)) {
    const std::string path = path_of(model);
    py::gil_scoped_release release;
    return api::load_model(path, pipeline);
  }
  if (is_mesh_tuple(model)) return build(model, py::none(), pipeline).mrg;
  throw py::type_error("expected an Mrg, a Model, a path or a (V, F) tuple");
}

}  // namespace topomatch::python

PYBIND11_MODULE(_core, m) {
  using namespace topomatch;
  using namespace topomatch::python;
  m.doc() =
      "Topology Matching (Hilaga et al., SIGGRAPH 2001): Multiresolutional Reeb Graphs, their similarity, "
      "corresponding parts and shape databases. Reference: docs/python.md.";
  m.attr("__version__") = version_string();
  register_exceptions(m);
  m.def("setting_names", &api::setting_names, "The names build and match settings accept.");
  m.def(
      "configuration",
      [](const py::object& options, const py::kwargs& kwargs) {
        return from_json(api::provenance_json(configuration_of(options, kwargs)));
      },
      py::arg("options") = py::none(), "The full configuration these settings give, as the CLI's \"made_with\".");
  register_mrg(m);
  register_model(m);
  register_compare(m);
  register_database(m);
  register_distributed(m);
}
