#include "cli/options.h"

#include <unistd.h>

#include <cstdio>
#include <type_traits>

namespace topomatch::cli {

void add_pipeline_flags(CLI::App& cmd, PipelineOptions& options) {
  for_each_param(options, [&](const ParamSpec& spec, auto& field) {
    using T = std::decay_t<decltype(field)>;
    const std::string flag(spec.flag), help(spec.help);
    if constexpr (std::is_same_v<T, bool>) {
      cmd.add_flag("!" + flag, field, help);
    } else {
      cmd.add_option(flag, field, help)
          ->check(CLI::Range(static_cast<T>(spec.min), static_cast<T>(spec.max)))
          ->capture_default_str();
    }
  });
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
