#include "db/query.h"

#include <fmt/format.h>

#include <vector>

#include "common/error.h"
#include "mesh/io.h"
#include "reeb/mrg_io.h"

namespace topomatch {

namespace {

PipelineOptions database_pipeline_options(const MrgParams& params) {
  try {
    return pipeline_options_for(params);
  } catch (const InputError& e) {
    throw DatabaseError(std::string("the database's ") + e.what());
  }
}

}  // namespace

Query resolve_query(const std::string& text, std::span<const Entry> entries, Descriptor descriptor,
                    const DatabaseParams& params, std::string* label) {
  Query q;
  std::error_code ec;
  const std::filesystem::path path(text);
  if (std::filesystem::is_regular_file(path, ec)) {
    if (label) *label = text;
    std::string ext = path.extension().string();
    bool mrg_file = ext == ".tmrg" || ext == ".json" || looks_like_mrg_file(path);
    if (mrg_file) {
      if (descriptor != Descriptor::mrg)
        throw InputError(fmt::format("{}: an MRG file can only be searched with --descriptor mrg", text));
      Mrg mrg = load_mrg(path);
      if (!(mrg.params == params.mrg))
        throw InputError(fmt::format("{}: MRG built with other parameters than the database's (rnum {} vs {}, "
                                     "denoise {} vs {})",
                                     text, mrg.params.rnum, params.mrg.rnum, mrg.params.denoise, params.mrg.denoise));
      q.mrg.emplace(mrg, text);
      q.sums = range_sums(*q.mrg);
      return q;
    }
    if (descriptor == Descriptor::mrg) {
      PipelineResult built = build_mrg_from_file(path, database_pipeline_options(params.mrg));
      q.mrg.emplace(built.mrg, text);
      q.sums = range_sums(*q.mrg);
    } else {
      q.d2 = d2_histogram(load_mesh(path), params.d2, text);
    }
    return q;
  }
  std::vector<const Entry*> named;
  for (const Entry& e : entries)
    if (e.name == text) named.push_back(&e);
  if (named.empty())
    throw InputError(fmt::format("{}: neither a file nor the name of a model in the database", text));
  if (named.size() > 1) {
    std::string paths;
    for (const Entry* e : named) paths += "\n  " + e->path;
    throw InputError(fmt::format("{}: {} models have this name; give the file instead:{}", text, named.size(), paths));
  }
  if (label) *label = fmt::format("{} ({})", text, named[0]->path);
  q.mrg = named[0]->mrg;
  q.sums = named[0]->sums;
  q.d2 = named[0]->d2;
  return q;
}

}  // namespace topomatch
