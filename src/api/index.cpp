// index_database in steps (IndexSession): the driver side of a distributed
// index run, sharing db/index.h's plan, build and commit steps with a local one.

#include <algorithm>

#include "api/api.h"
#include "db/outcome_io.h"

namespace topomatch::api {

IndexSession::IndexSession(const std::filesystem::path& database, const IndexOptions& options, bool rebuild)
    : db_(Database::open_for_writing(database, database_params(options), rebuild)), options_(options) {}

std::vector<IndexTask> IndexSession::plan(const std::vector<std::filesystem::path>& inputs) {
  std::vector<IndexTask> tasks = plan_index(db_, collect_model_files(inputs), options_);
  summary_.total = tasks.size();
  return tasks;
}

IndexOutcome IndexSession::commit(std::span<const std::byte> result) {
  IndexOutcome outcome = decode_index_outcome(result);
  if (!outcome.skipped) check_record(outcome.record, db_.params(), options_);
  commit_outcome(db_, outcome, summary_);
  return outcome;
}

void IndexSession::commit_failure(const std::filesystem::path& file, const std::string& error) {
  commit_outcome(db_, IndexOutcome{false, false, failed_record(file, error)}, summary_);
}

IndexSummary IndexSession::summary() const {
  IndexSummary out = summary_;
  std::sort(out.failures.begin(), out.failures.end(),
            [](const IndexFailure& a, const IndexFailure& b) { return a.path < b.path; });
  return out;
}

std::vector<std::byte> build_index_result(const IndexTask& task, const IndexOptions& options) {
  return encode_index_outcome(run_index_task(task, options));
}

}  // namespace topomatch::api
