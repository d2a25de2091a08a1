#include "cli/options.h"

#include <unistd.h>

#include <cstdio>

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

void add_descriptor_flag(CLI::App& cmd, std::string& descriptor, const std::string& help) {
  cmd.add_option("--descriptor", descriptor, help)->check(CLI::IsMember({"mrg", "d2"}))->capture_default_str();
}

Progress::Progress(std::string label, std::size_t total)
    : label_(std::move(label)),
      total_(total),
      enabled_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void Progress::update(std::size_t done, std::size_t total) {
  total_ = total;
  update(done);
}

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
