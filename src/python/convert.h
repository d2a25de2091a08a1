#pragma once
// Conversions between Python objects and the API's types, shared by the
// module's source files (module.cpp registers everything).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "api/api.h"
#include "api/json.h"

namespace topomatch::python {

namespace py = pybind11;

/// A Python value (None, bool, int, float, str, list/tuple, dict, numpy
/// scalars) as JSON; TypeError for anything else.
nlohmann::json to_json(py::handle value);
/// JSON as Python objects (dict, list, str, int, float, bool, None).
py::object from_json(const nlohmann::json& value);

/// The configuration of `options` (a dict or None) with `kwargs` over it,
/// keyed by the JSON names of api/json.h's configuration_from_json.
Configuration configuration_of(const py::object& options, const py::kwargs& kwargs);

/// The index options of the Python index functions: the pipeline of
/// configuration_of(options, kwargs), descriptor "mrg" | "d2" | "both"
/// (ValueError otherwise), d2 None or a dict of D2 options (pairs, bins,
/// seed; InputError for others or out of range).
IndexOptions index_options_of(const std::string& descriptor, const py::object& d2, const py::object& options,
                              const py::kwargs& kwargs);

/// (V, F) arrays as a TriMesh: V float (n, 3), F integer (m, 3) with indices
/// in [0, n). Throws InputError ("mesh arrays: ...") otherwise.
TriMesh mesh_of(const py::object& vertices, const py::object& faces);

/// A TriMesh as (V float64 (n, 3), F uint32 (m, 3)).
py::tuple mesh_arrays(const TriMesh& mesh);

/// A model argument: an Mrg, a path (MRG file or mesh, as api::load_model)
/// or a (V, F) tuple, as an MRG built with `pipeline`.
Mrg model_of(const py::object& model, const PipelineOptions& pipeline);

/// True if `value` is a str or an os.PathLike.
bool is_path(const py::handle& value);
std::string path_of(const py::handle& value);

/// A contiguous numpy array of `values` with `shape` (its product = values.size()).
template <class T>
py::array_t<T> array_of(const std::vector<T>& values, std::vector<py::ssize_t> shape) {
  py::array_t<T> out(shape);
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

/// index()'s result: {total, indexed, skipped, failed, repaired, failures [(path, error)]}.
py::dict summary_dict(const IndexSummary& s);

void register_mrg(py::module_& m);
void register_compare(py::module_& m);
void register_database(py::module_& m);
void register_distributed(py::module_& m);

}  // namespace topomatch::python
