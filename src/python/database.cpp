// Shape databases: indexing, search (by path, model name, Mrg or arrays),
// the all-pairs matrix and retrieval statistics.

#include <pybind11/stl.h>

#include <filesystem>

#include "python/convert.h"

namespace topomatch::python {

namespace {

namespace fs = std::filesystem;

py::dict index(const py::object& db, const py::object& paths, const std::string& descriptor, bool rebuild,
               const py::object& options, const py::kwargs& kwargs) {
  const IndexOptions o = index_options_of(descriptor, py::none(), options, kwargs);
  std::vector<fs::path> inputs;
  if (is_path(paths)) inputs.emplace_back(path_of(paths));
  else
    for (py::handle p : paths) inputs.emplace_back(path_of(p));
  const fs::path database = path_of(db);
  IndexSummary s;
  {
    py::gil_scoped_release release;
    s = api::index_database(database, inputs, o, rebuild);
  }
  return summary_dict(s);
}

// A path, or a list of paths of shards read as one (db/shards.h).
void set_databases(api::DatabaseSearchOptions& o, const py::object& db) {
  if (is_path(db)) {
    o.database = path_of(db);
    return;
  }
  std::vector<fs::path> files;
  for (py::handle p : db) files.emplace_back(path_of(p));
  if (files.empty()) throw py::value_error("db: no database given");
  o.database = files.front();
  o.more_databases.assign(files.begin() + 1, files.end());
}

py::object merge(const py::object& db, const py::object& shards) {
  const fs::path database = path_of(db);
  std::vector<fs::path> files;
  for (py::handle p : shards) files.emplace_back(path_of(p));
  MergeSummary s;
  {
    py::gil_scoped_release release;
    s = api::merge_shards(database, files);
  }
  return from_json(api::merge_json(s));
}

py::object search(const py::object& db, const py::object& query, std::size_t k, const std::string& descriptor,
                  bool exhaustive, const py::object& options, const py::kwargs& kwargs) {
  api::DatabaseSearchOptions o;
  set_databases(o, db);
  o.descriptor = parse_descriptor(descriptor);
  o.search.k = k;
  o.search.prune = !exhaustive;
  o.search.match = configuration_of(options, kwargs).match;
  api::DatabaseSearch s;
  std::string label;
  if (is_path(query)) {
    label = path_of(query);
    py::gil_scoped_release release;
    s = api::search_database(label, o);
  } else if (py::isinstance<Mrg>(query)) {
    label = "(Mrg)";
    const Mrg& mrg = query.cast<const Mrg&>();
    py::gil_scoped_release release;
    s = api::search_database(mrg, o);
  } else {
    if (!((py::isinstance<py::tuple>(query) || py::isinstance<py::list>(query)) && py::len(query) == 2))
      throw py::type_error("search takes a path, a model name, an Mrg or a (V, F) tuple");
    label = "(arrays)";
    const TriMesh mesh = mesh_of(query[py::int_(0)], query[py::int_(1)]);
    py::gil_scoped_release release;
    s = api::search_database(mesh, o);
  }
  return from_json(api::search_json(label, o, s));
}

py::object evaluate(const py::object& classes, const py::object& matrix, const py::object& db,
                    const std::string& descriptor, const py::object& options, const py::kwargs& kwargs) {
  api::EvaluationOptions o;
  o.classes = path_of(classes);
  if (!matrix.is_none()) o.matrix = path_of(matrix);
  if (!db.is_none()) o.database = path_of(db);
  o.descriptor = parse_descriptor(descriptor);
  o.match = configuration_of(options, kwargs).match;
  api::Evaluation e;
  {
    py::gil_scoped_release release;
    e = api::evaluate_retrieval(o);
  }
  return from_json(api::eval_json(o, e));
}

SimilarityMatrix matrix(const py::object& db, const std::string& descriptor, const py::object& options,
                        const py::kwargs& kwargs) {
  const fs::path database = path_of(db);
  const Descriptor d = parse_descriptor(descriptor);
  const MatchOptions match = configuration_of(options, kwargs).match;
  py::gil_scoped_release release;
  return api::database_matrix(database, d, match);
}

// A database named by its path; the file is opened by each call.
struct DatabaseHandle {
  std::string path;
};

}  // namespace

py::dict summary_dict(const IndexSummary& s) {
  py::dict out;
  out["total"] = s.total;
  out["indexed"] = s.indexed;
  out["skipped"] = s.skipped;
  out["failed"] = s.failed;
  out["repaired"] = s.repaired;
  py::list failures;
  for (const IndexFailure& f : s.failures) failures.append(py::make_tuple(f.path, f.error));
  out["failures"] = failures;
  return out;
}

void register_database(py::module_& m) {
  const char* settings = " Matching settings (preset, w, matched_adjacency, ...) as a dict `options` or keywords.";
  m.def("index", &index, py::arg("db"), py::arg("paths"), py::arg("descriptor") = "both", py::arg("rebuild") = false,
        py::arg("options") = py::none(),
        "Adds mesh files and folders (searched recursively) to the database at `db`, created if needed; MRG "
        "settings as build_mrg. Returns {total, indexed, skipped, failed, repaired, failures}.");
  m.def("search", &search, py::arg("db"), py::arg("query"), py::arg("k") = 10, py::arg("descriptor") = "mrg",
        py::arg("exhaustive") = false, py::arg("options") = py::none(),
        (std::string("Top-k of a query (a mesh or MRG path, a model name of the database, an Mrg built with the "
                     "database's parameters, or (V, F)), as search --json; `db` is a path or a list of shard paths "
                     "searched as one.") +
         settings)
            .c_str());
  m.def("merge", &merge, py::arg("db"), py::arg("shards"),
        "Merges the shard databases `shards` into `db` (as `topomatch db merge`: the newest row per path; refused, "
        "writing nothing, if a shard has another schema version or other parameters). Returns the summary dict of "
        "`db merge --json`.");
  m.def("matrix", &matrix, py::arg("db"), py::arg("descriptor") = "mrg", py::arg("options") = py::none(),
        (std::string("The all-pairs similarity Matrix of a database (as `topomatch matrix`).") + settings).c_str());
  m.def(
      "eval", &evaluate, py::arg("classes"), py::arg("matrix") = py::none(), py::arg("db") = py::none(),
      py::arg("descriptor") = "mrg", py::arg("options") = py::none(),
      (std::string("PSB retrieval statistics of a matrix TSV or a database (exactly one), as eval --json.") + settings)
          .c_str());
  py::class_<DatabaseHandle>(m, "Database", "A shape database file; each method calls the function of its name.")
      .def(py::init([](const py::object& path) { return DatabaseHandle{path_of(path)}; }), py::arg("path"))
      .def_readonly("path", &DatabaseHandle::path)
      .def(
          "index",
          [](const DatabaseHandle& d, const py::object& paths, const std::string& descriptor, bool rebuild,
             const py::object& options,
             const py::kwargs& kwargs) { return index(py::str(d.path), paths, descriptor, rebuild, options, kwargs); },
          py::arg("paths"), py::arg("descriptor") = "both", py::arg("rebuild") = false, py::arg("options") = py::none())
      .def(
          "search",
          [](const DatabaseHandle& d, const py::object& query, std::size_t k, const std::string& descriptor,
             bool exhaustive, const py::object& options, const py::kwargs& kwargs) {
            return search(py::str(d.path), query, k, descriptor, exhaustive, options, kwargs);
          },
          py::arg("query"), py::arg("k") = 10, py::arg("descriptor") = "mrg", py::arg("exhaustive") = false,
          py::arg("options") = py::none())
      .def(
          "matrix",
          [](const DatabaseHandle& d, const std::string& descriptor, const py::object& options,
             const py::kwargs& kwargs) { return matrix(py::str(d.path), descriptor, options, kwargs); },
          py::arg("descriptor") = "mrg", py::arg("options") = py::none())
      .def(
          "eval",
          [](const DatabaseHandle& d, const py::object& classes, const std::string& descriptor,
             const py::object& options, const py::kwargs& kwargs) {
            return evaluate(classes, py::none(), py::str(d.path), descriptor, options, kwargs);
          },
          py::arg("classes"), py::arg("descriptor") = "mrg", py::arg("options") = py::none());
}

}  // namespace topomatch::python
