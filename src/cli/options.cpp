#include "cli/options.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "reeb/mrg_io.h"

namespace topomatch::cli {

void add_pipeline_flags(CLI::App& cmd, PipelineOptions& options) {
  cmd.add_option("--rnum", options.rnum, "Resolution number: levels of the MRG, 2^(rnum-1) finest ranges")
      ->check(CLI::Range(1u, 16u))
      ->capture_default_str();
  cmd.add_option("--base-radius", options.base_radius_factor,
                 "Base vertex radius factor f: r = sqrt(f * area)")
      ->check(CLI::Range(1e-6, 1.0))
      ->capture_default_str();
  cmd.add_flag("!--no-resample", options.resample, "Do not split edges longer than p");
  cmd.add_option("--resample-factor", options.resample_factor, "Resampling threshold p = factor * r")
      ->check(CLI::Range(0.01, 100.0))
      ->capture_default_str();
  cmd.add_flag("!--no-shortcuts", options.shortcut_edges, "Do not add short-cut edges (Figure 6)");
  cmd.add_option("--denoise", options.denoise,
                 "Denoise before resampling (not in the paper): curvature flow with length scale X * r; 0 = off")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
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
