// Indexing in steps, for the distributed driver (topomatch/distributed.py):
// IndexSession on the driver (plan, commit), build_index_result on a worker.
// Tasks travel as (path, stored_hash, damaged) tuples, results as the bytes
// of db/outcome_io.h, options as plain settings: all of it pickles.

#include <pybind11/stl.h>

#include <tbb/global_control.h>

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>

#include "common/error.h"
#include "python/convert.h"

namespace topomatch::python {

IndexOptions index_options_of(const std::string& descriptor, const py::object& d2, const py::object& options,
                              const py::kwargs& kwargs) {
  IndexOptions o;
  o.pipeline = configuration_of(options, kwargs).pipeline;
  if (descriptor != "mrg" && descriptor != "d2" && descriptor != "both")
    throw py::value_error("descriptor must be 'mrg', 'd2' or 'both'");
  o.build_mrg = descriptor != "d2";
  o.build_d2 = descriptor != "mrg";
  if (d2.is_none()) return o;
  for (const auto& [key, value] : d2.cast<py::dict>()) {
    const std::string k = key.cast<std::string>();
    if (k == "pairs") o.d2.pairs = value.cast<std::uint32_t>();
    else if (k == "bins") o.d2.bins = value.cast<std::uint32_t>();
    else if (k == "seed") o.d2.seed = value.cast<std::uint64_t>();
    else throw InputError("d2: unknown option '" + k + "' (known: pairs, bins, seed)");
  }
  if (o.d2.pairs < 2) throw InputError("d2: pairs must be at least 2");
  if (o.d2.bins < 1 || o.d2.bins > 1'000'000) throw InputError("d2: bins must be in [1, 1000000]");
  return o;
}

namespace {

namespace fs = std::filesystem;

py::tuple task_tuple(const IndexTask& t) { return py::make_tuple(t.file.string(), t.stored_hash, t.damaged); }

IndexTask task_of(const py::object& t) {
  const py::tuple tuple = py::tuple(t);
  if (tuple.size() != 3) throw py::type_error("a task is a (path, stored_hash, damaged) tuple");
  return {fs::path(path_of(tuple[0])), tuple[1].cast<std::string>(), tuple[2].cast<bool>()};
}

py::dict outcome_dict(const IndexOutcome& o) {
  py::dict out;
  out["path"] = o.record.path;
  out["name"] = o.record.name;
  out["status"] = o.skipped ? "skipped" : o.record.ok ? "indexed" : "failed";
  out["repaired"] = o.repaired;
  out["error"] = o.record.error;
  out["build_ms"] = o.record.build_ms;
  return out;
}

}  // namespace

void register_distributed(py::module_& m) {
  py::class_<api::IndexSession>(m, "IndexSession",
                                "A database opened by its one writer for an index run in steps (docs/scale.md): "
                                "plan() the tasks, build each with build_index_result anywhere, commit() each result.")
      .def(py::init([](const py::object& db, const std::string& descriptor, bool rebuild, const py::object& d2,
                       const py::object& options, const py::kwargs& kwargs) {
             const IndexOptions o = index_options_of(descriptor, d2, options, kwargs);
             const fs::path database = path_of(db);
             py::gil_scoped_release release;
             return std::make_unique<api::IndexSession>(database, o, rebuild);
           }),
           py::arg("db"), py::arg("descriptor") = "both", py::arg("rebuild") = false, py::arg("d2") = py::none(),
           py::arg("options") = py::none())
      .def_property_readonly("path", [](const api::IndexSession& s) { return s.path().string(); })
      .def(
          "plan",
          [](api::IndexSession& s, const py::object& paths) {
            std::vector<fs::path> inputs;
            if (is_path(paths)) inputs.emplace_back(path_of(paths));
            else
              for (py::handle p : paths) inputs.emplace_back(path_of(p));
            std::vector<IndexTask> tasks;
            {
              py::gil_scoped_release release;
              tasks = s.plan(inputs);
            }
            py::list out;
            for (const IndexTask& t : tasks) out.append(task_tuple(t));
            return out;
          },
          py::arg("paths"),
          "The tasks (path, stored_hash, damaged) of the mesh files among `paths` (folders searched "
          "recursively), in path order, against the stored rows.")
      .def(
          "commit",
          [](api::IndexSession& s, const py::bytes& result) {
            const std::string bytes = result;
            IndexOutcome o;
            {
              py::gil_scoped_release release;
              o = s.commit(std::as_bytes(std::span(bytes.data(), bytes.size())));
            }
            return outcome_dict(o);
          },
          py::arg("result"),
          "Checks and commits one result of build_index_result (nothing for a skip); returns {path, name, status "
          "('indexed', 'skipped', 'failed'), repaired, error, build_ms}. InputError for damaged bytes or other "
          "options: nothing written.")
      .def(
          "commit_failure",
          [](api::IndexSession& s, const py::object& path, const std::string& error) {
            s.commit_failure(path_of(path), error);
          },
          py::arg("path"), py::arg("error"), "Records the file as failed with `error` (its build never returned).")
      .def(
          "summary", [](const api::IndexSession& s) { return summary_dict(s.summary()); },
          "The counts so far, as index() returns them.");
  m.def(
      "model_files",
      [](const py::object& paths) {
        std::vector<fs::path> inputs;
        if (is_path(paths)) inputs.emplace_back(path_of(paths));
        else
          for (py::handle p : paths) inputs.emplace_back(path_of(p));
        std::vector<std::string> out;
        for (const fs::path& f : collect_model_files(inputs)) out.push_back(f.string());
        return out;
      },
      py::arg("paths"),
      "The files index() would index: each file as given, mesh files under each folder (recursively); absolute, "
      "sorted. InputError names a path that does not exist.");
  m.def(
      "build_index_result",
      [](const py::object& task, const std::string& descriptor, const py::object& d2, std::size_t threads,
         const py::object& options, const py::kwargs& kwargs) {
        const IndexTask t = task_of(task);
        const IndexOptions o = index_options_of(descriptor, d2, options, kwargs);
        std::vector<std::byte> bytes;
        {
          py::gil_scoped_release release;
          std::optional<tbb::global_control> limit;
          if (threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, threads);
          bytes = api::build_index_result(t, o);
        }
        return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
      },
      py::arg("task"), py::arg("descriptor") = "both", py::arg("d2") = py::none(), py::arg("threads") = 0,
      py::arg("options") = py::none(),
      "A worker's half of an index run: hashes the task's file and, unless it is stored unchanged, builds its "
      "record (threads: at most this many, 0 all cores). Returns the result as bytes for IndexSession.commit. "
      "Never raises for a bad file: the result records its error.");
}

}  // namespace topomatch::python
