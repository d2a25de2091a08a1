#include "cli/options.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

#include "reeb/mrg_io.h"

namespace topomatch::cli {

PresetBinding& preset_binding(CLI::App& cmd) {
  static std::map<const CLI::App*, std::unique_ptr<PresetBinding>> bindings;
  auto& slot = bindings[&cmd];
  if (slot) return *slot;
  slot = std::make_unique<PresetBinding>();
  PresetBinding* b = slot.get();
  cmd.add_option("--preset", b->name,
                 "Named configuration of every MRG and matching option (paper: the paper's exactly); "
                 "flags given explicitly override it")
      ->check(CLI::IsMember(preset_names()))
      ->capture_default_str();
  cmd.parse_complete_callback([b] {
    const Configuration c = preset_configuration(b->name);
    for (const auto& apply : b->appliers) apply(c);
  });
  return *b;
}

Configuration configuration_of(CLI::App& cmd, const PipelineOptions& pipeline, const MatchOptions& match) {
  return {preset_binding(cmd).name, pipeline, match};
}

namespace {

// Binds `field` of PipelineOptions to `opt`: it takes the preset's value unless given.
template <class T>
void bind_pipeline(PresetBinding& b, CLI::Option* opt, T& field, T PipelineOptions::*member) {
  b.appliers.push_back([opt, &field, member](const Configuration& c) {
    if (opt->count() == 0) field = c.pipeline.*member;
  });
}

}  // namespace

void add_pipeline_flags(CLI::App& cmd, PipelineOptions& options) {
  PresetBinding& b = preset_binding(cmd);
  const PipelineOptions d = preset_configuration(default_preset).pipeline;
  options.rnum = d.rnum;
  options.base_radius_factor = d.base_radius_factor;
  options.resample = d.resample;
  options.resample_factor = d.resample_factor;
  options.shortcut_edges = d.shortcut_edges;
  options.denoise = d.denoise;
  options.area_bins = d.area_bins;
  auto* o = cmd.add_option("--rnum", options.rnum, "Resolution number: levels of the MRG, 2^(rnum-1) finest ranges")
                ->check(CLI::Range(1u, 16u))
                ->capture_default_str();
  bind_pipeline(b, o, options.rnum, &PipelineOptions::rnum);
  o = cmd.add_option("--base-radius", options.base_radius_factor, "Base vertex radius factor f: r = sqrt(f * area)")
          ->check(CLI::Range(1e-6, 1.0))
          ->capture_default_str();
  bind_pipeline(b, o, options.base_radius_factor, &PipelineOptions::base_radius_factor);
  o = cmd.add_flag("!--no-resample", options.resample, "Do not split edges longer than p");
  bind_pipeline(b, o, options.resample, &PipelineOptions::resample);
  o = cmd.add_option("--resample-factor", options.resample_factor, "Resampling threshold p = factor * r")
          ->check(CLI::Range(0.01, 100.0))
          ->capture_default_str();
  bind_pipeline(b, o, options.resample_factor, &PipelineOptions::resample_factor);
  o = cmd.add_flag("!--no-shortcuts", options.shortcut_edges, "Do not add short-cut edges (Figure 6)");
  bind_pipeline(b, o, options.shortcut_edges, &PipelineOptions::shortcut_edges);
  o = cmd.add_option("--denoise", options.denoise,
                     "Denoise before resampling (not in the paper): curvature flow with length scale X * r; 0 = off")
          ->check(CLI::Range(0.0, 10.0))
          ->capture_default_str();
  bind_pipeline(b, o, options.denoise, &PipelineOptions::denoise);
  o = cmd.add_option("--area-bins", options.area_bins,
                     "Split each R-node's area by this many octaves of mean curvature (section 7; 0 = off, "
                     "the paper)")
          ->check(CLI::Range(0u, max_area_bins))
          ->capture_default_str();
  bind_pipeline(b, o, options.area_bins, &PipelineOptions::area_bins);
}

bool is_mrg_path(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".tmrg" || ext == ".json") return true;
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec) && looks_like_mrg_file(path);
}

Mrg mrg_of(const std::string& path, const PipelineOptions& options) {
  if (is_mrg_path(path)) return load_mrg(path);
  return build_mrg_from_file(path, options).mrg;
}

nlohmann::json to_json(const StageTimes& times) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, ms] : times.stages) j[name] = ms;
  return j;
}

nlohmann::json to_json(const MeshStats& s) {
  return {{"vertices", s.vertices},
          {"triangles", s.triangles},
          {"vertices_resampled", s.vertices_resampled},
          {"dropped_triangles", s.dropped_triangles},
          {"welded_vertices", s.welded_vertices},
          {"shortcut_edges", s.shortcut_edges},
          {"base_vertices", s.base_vertices},
          {"components", s.components},
          {"area", s.area}};
}

nlohmann::json to_json(const MrgParams& p) { return nlohmann::json(mrg_params_to_json(p)); }

Progress::Progress(std::string label, std::size_t total)
    : label_(std::move(label)),
      total_(total),
      enabled_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void Progress::update(std::size_t done) {
  if (!enabled_) return;
  auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  double elapsed = std::chrono::duration<double>(now - start_).count();
  double rate = elapsed > 0 ? done / elapsed : 0;
  double left = rate > 0 ? (total_ - done) / rate : 0;
  std::fprintf(stderr, "\r%s %zu/%zu  %.1f/s  %.0fs left   ", label_.c_str(), done, total_, rate, left);
  std::fflush(stderr);
}

void Progress::finish() {
  if (!enabled_) return;
  update(total_);
  std::fprintf(stderr, "\n");
}

}  // namespace topomatch::cli
