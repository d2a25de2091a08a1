// Managing a database: listing, removing and renaming its models; merging shards.

#include <fmt/format.h>

#include <filesystem>
#include <set>

#include "api/api.h"
#include "common/error.h"

namespace topomatch::api {
namespace {

// The path of the one model `item` names: its path (as given or made absolute), else its name.
std::string path_of(const std::vector<ModelRecord>& rows, const std::string& item, const std::string& database) {
  std::error_code ec;
  const std::string absolute = std::filesystem::absolute(item, ec).lexically_normal().string();
  std::vector<const ModelRecord*> named;
  for (const ModelRecord& r : rows) {
    if (r.path == item || r.path == absolute) return r.path;
    if (r.name == item) named.push_back(&r);
  }
  if (named.empty()) throw InputError(fmt::format("{}: no model with the name or path '{}'", database, item));
  if (named.size() > 1) {
    std::string paths;
    for (const ModelRecord* r : named) paths += "\n  " + r->path;
    throw InputError(
        fmt::format("{}: {} models are named '{}'; give the path instead:{}", database, named.size(), item, paths));
  }
  return named[0]->path;
}

Database open_to_change(const std::filesystem::path& database) {
  const DatabaseParams params = Database::open(database).params();  // checked read-only first
  return Database::open_for_writing(database, params, false);
}

}  // namespace

std::vector<ModelRecord> database_models(const std::filesystem::path& database) {
  return Database::open(database).records(false);
}

std::vector<std::string> remove_models(const std::filesystem::path& database, const std::vector<std::string>& items) {
  const std::vector<ModelRecord> rows = database_models(database);
  std::vector<std::string> paths;
  std::set<std::string> seen;
  for (const std::string& item : items)
    if (std::string p = path_of(rows, item, database.string()); seen.insert(p).second) paths.push_back(std::move(p));
  open_to_change(database).remove(paths);
  return paths;
}

std::string rename_model(const std::filesystem::path& database, const std::string& item, const std::string& name) {
  if (name.empty() || name.find_first_of("\t\r\n") != std::string::npos)
    throw InputError(fmt::format("'{}' is not a model name (empty, or holds a tab or newline)", name));
  const std::vector<ModelRecord> rows = database_models(database);
  const std::string path = path_of(rows, item, database.string());
  for (const ModelRecord& r : rows)
    if (r.name == name && r.path != path)
      throw InputError(fmt::format("{}: the name '{}' is already the model {}'s", database.string(), name, r.path));
  open_to_change(database).rename(path, name);
  return path;
}

MergeSummary merge_shards(const std::filesystem::path& database, const std::vector<std::filesystem::path>& shards,
                          const ProgressFn& progress) {
  return merge_databases(database, shards, MergeOptions{}, progress);
}

}  // namespace topomatch::api
