#include "db/index.h"

#include <fmt/format.h>
#include <tbb/concurrent_queue.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <exception>
#include <new>
#include <thread>

#include "common/error.h"
#include "common/timer.h"
#include "db/entries.h"
#include "db/hash.h"
#include "descriptors/d2.h"
#include "mesh/io.h"
#include "reeb/mrg_io.h"

namespace topomatch {

DatabaseParams database_params(const IndexOptions& options) { return {mrg_params(options.pipeline), options.d2}; }

std::string model_name(const std::filesystem::path& path) {
  std::string name = path.filename().string();
  auto dot = name.find('.');
  return dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
}

bool has_mesh_extension(const std::filesystem::path& path) {
  std::filesystem::path p = path.filename();
  std::string ext = p.extension().string();
  std::string lower = ext;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (lower == ".gz") {
    p = p.stem();
    ext = p.extension().string();
  }
  return ext.size() > 1 && is_mesh_extension_supported(ext);
}

std::vector<std::filesystem::path> collect_model_files(const std::vector<std::filesystem::path>& inputs) {
  std::vector<std::filesystem::path> files;
  for (const auto& input : inputs) {
    std::error_code ec;
    auto status = std::filesystem::status(input, ec);
    if (ec || !std::filesystem::exists(status))
      throw InputError(fmt::format("{}: no such file or folder", input.string()));
    auto absolute = std::filesystem::absolute(input).lexically_normal();
    if (std::filesystem::is_directory(status)) {
      std::filesystem::recursive_directory_iterator it(absolute, ec), end;
      if (ec) throw InputError(fmt::format("{}: cannot read folder: {}", input.string(), ec.message()));
      for (; it != end; it.increment(ec)) {
        if (ec) throw InputError(fmt::format("{}: cannot read folder: {}", input.string(), ec.message()));
        std::error_code fec;
        if (it->is_regular_file(fec) && has_mesh_extension(it->path())) files.push_back(it->path().lexically_normal());
      }
    } else {
      files.push_back(absolute);
    }
  }
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  return files;
}

ModelRecord build_record(const std::filesystem::path& file, const IndexOptions& options) {
  ModelRecord r;
  r.path = file.string();
  r.name = model_name(file);
  Stopwatch watch;
  try {
    r.hash = sha256_file(file);
    std::error_code ec;
    r.size = std::filesystem::file_size(file, ec);
    TriMesh raw = load_mesh(file);
    if (options.build_mrg) {
      PipelineOptions po = options.pipeline;
      po.keep_parts = false;
      PipelineResult built = build_mrg_from_mesh(raw, po);
      r.stats = built.mrg.stats;
      r.rnodes = built.mrg.nodes.size();
      r.mrg = encode_mrg(built.mrg, false);
      add_search_index(r, built.mrg);
    } else {
      r.stats.vertices = raw.vertex_count();
      r.stats.triangles = raw.triangle_count();
      r.stats.area = surface_area(raw);
    }
    if (options.build_d2) r.d2 = encode_d2(d2_histogram(raw, options.d2, r.path));
    r.ok = true;
  } catch (const std::bad_alloc&) {
    r.error = fmt::format("{}: out of memory", r.path);
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  if (!r.ok) {
    r.stats = {};
    r.rnodes = 0;
    r.mrg.clear();
    r.d2.clear();
    if (r.hash.empty()) r.hash = "unreadable";
  }
  r.build_ms = watch.lap();
  return r;
}

std::vector<IndexTask> plan_index(const Database& db, const std::vector<std::filesystem::path>& files,
                                  const IndexOptions& options) {
  if (db.params() != database_params(options))
    throw DatabaseError(fmt::format("{}: opened with other parameters than the index options", db.path().string()));
  const auto stored = db.stored_files(/*verify_blobs=*/true);
  std::vector<IndexTask> tasks(files.size());
  for (std::size_t i = 0; i < files.size(); ++i) {
    tasks[i].file = files[i];
    auto it = stored.find(files[i].string());
    if (it == stored.end() || !it->second.ok) continue;
    const StoredFile& f = it->second;
    if ((options.build_mrg && !(f.has_mrg && f.indexed)) || (options.build_d2 && !f.has_d2)) continue;
    tasks[i].stored_hash = f.hash;
    tasks[i].damaged = f.damaged;
  }
  return tasks;
}

IndexOutcome run_index_task(const IndexTask& task, const IndexOptions& options) {
  IndexOutcome out;
  if (!task.stored_hash.empty()) {
    bool same = false;
    try {
      same = sha256_file(task.file) == task.stored_hash;
    } catch (const Error&) {
      same = false;  // unreadable now: rebuild to record the error
    }
    out.skipped = same && !task.damaged;
    out.repaired = same && task.damaged;
  }
  if (out.skipped) {
    out.record.path = task.file.string();
    out.record.name = model_name(task.file);
  } else {
    out.record = build_record(task.file, options);
  }
  return out;
}

void commit_outcome(Database& db, const IndexOutcome& outcome, IndexSummary& summary) {
  if (outcome.skipped) {
    ++summary.skipped;
    return;
  }
  db.put(outcome.record);
  if (outcome.record.ok) {
    ++summary.indexed;
    summary.repaired += outcome.repaired;
  } else {
    ++summary.failed;
    summary.failures.push_back({outcome.record.path, outcome.record.error});
  }
}

ModelRecord failed_record(const std::filesystem::path& file, const std::string& error) {
  ModelRecord r;
  r.path = file.string();
  r.name = model_name(file);
  r.hash = "unreadable";  // never hashed: a failed row is built again by every run
  r.error = error;
  return r;
}

void check_record(const ModelRecord& record, const DatabaseParams& params, const IndexOptions& options) {
  const std::string& what = record.path;
  if (!record.ok) {
    if (!record.mrg.empty() || !record.d2.empty() || !record.search_sums.empty() || !record.search_mrg.empty())
      throw InputError(fmt::format("{}: a failed record holds descriptors", what));
    return;
  }
  if (options.build_mrg == record.mrg.empty() || options.build_d2 == record.d2.empty() ||
      options.build_mrg == record.search_sums.empty())
    throw InputError(fmt::format("{}: the record does not hold the descriptors requested", what));
  if (!record.mrg.empty() && !(decode_mrg(record.mrg, what).params == params.mrg))
    throw InputError(fmt::format("{}: the record's MRG was built with other parameters than the database's", what));
  if (!record.d2.empty()) (void)decode_d2(record.d2, what);
  if (!record.search_sums.empty()) {
    ModelRecord index;
    index.search_sums = record.search_sums;
    index.search_mrg = record.search_mrg;
    (void)entry_of_row(std::move(index), params, what);
  }
}

IndexSummary index_files(Database& db, const std::vector<std::filesystem::path>& files, const IndexOptions& options,
                         const std::function<void(std::size_t, std::size_t)>& progress) {
  const std::vector<IndexTask> tasks = plan_index(db, files, options);
  IndexSummary summary;
  summary.total = files.size();

  struct Result {
    std::size_t index = 0;
    IndexOutcome outcome;
  };
  tbb::concurrent_queue<Result> queue;
  std::atomic<bool> producer_done{false};
  std::atomic<bool> cancel{false};
  std::exception_ptr producer_error;

  std::thread producer([&] {
    try {
      tbb::parallel_for(std::size_t(0), tasks.size(), [&](std::size_t i) {
        Result res;
        res.index = i;
        if (!cancel.load()) res.outcome = run_index_task(tasks[i], options);
        queue.push(std::move(res));
      });
    } catch (...) {
      producer_error = std::current_exception();  // read after join()
    }
    producer_done = true;
  });

  std::vector<std::size_t> failed_at;  // file index of each failure, in commit order
  std::size_t done = 0;
  try {
    while (done < files.size()) {
      Result res;
      if (!queue.try_pop(res)) {
        // Every push happens before producer_done; an empty queue then means the producer failed.
        if (producer_done.load() && queue.empty()) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        continue;
      }
      ++done;
      const std::size_t before = summary.failures.size();
      commit_outcome(db, res.outcome, summary);
      if (summary.failures.size() > before) failed_at.push_back(res.index);
      if (progress) progress(done, files.size());
    }
  } catch (...) {
    cancel = true;
    producer.join();
    throw;
  }
  producer.join();
  if (producer_error) std::rethrow_exception(producer_error);
  // Failures in file order, whatever order the builds finished in.
  std::vector<std::size_t> order(failed_at.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return failed_at[a] < failed_at[b]; });
  std::vector<IndexFailure> sorted;
  for (std::size_t i : order) sorted.push_back(std::move(summary.failures[i]));
  summary.failures = std::move(sorted);
  return summary;
}

}  // namespace topomatch
