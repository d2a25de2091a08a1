#include "cli/options.h"

#include <unistd.h>

#include <cstdio>
#include <map>
#include <memory>
#include <type_traits>

#include "cli/help_format.h"
#include "common/error.h"

namespace topomatch::cli {

namespace {
bool forced_progress = false;
bool stage_line_open = false;
}  // namespace

void force_progress() { forced_progress = true; }
bool progress_enabled() { return forced_progress || ::isatty(STDERR_FILENO) == 1; }

std::function<void(const std::string&)> stage_progress(const std::string& label) {
  if (!progress_enabled()) return {};
  return [label](const std::string& stage) {
    std::fprintf(stderr, "\r%s: %s...          ", label.c_str(), stage.c_str());
    std::fflush(stderr);
    stage_line_open = true;
  };
}

void end_stage_progress() {
  if (!stage_line_open) return;
  std::fprintf(stderr, "\n");
  stage_line_open = false;
}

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

void add_pipeline_flags(CLI::App& cmd, PipelineOptions& options) {
  PresetBinding& b = preset_binding(cmd);
  static_cast<MrgParams&>(options) = preset_configuration(default_preset).pipeline;
  for_each_param(options, [&](const ParamSpec& spec, auto& field) {
    using T = std::decay_t<decltype(field)>;
    const std::string flag(spec.flag), help(spec.help), json(spec.json);
    CLI::Option* o = nullptr;
    if constexpr (std::is_same_v<T, bool>) {
      o = cmd.add_flag("!" + flag, field, help);
    } else if constexpr (is_text_param<T>) {
      o = cmd.add_option_function<std::string>(
                 flag, [&field](const std::string& text) { param_from_text(text, field); }, help)
              ->check([](const std::string& text) {
                try {
                  T parsed{};
                  param_from_text(text, parsed);
                  return std::string();
                } catch (const InputError& e) {
                  return std::string(e.what());
                }
              })
              ->default_str(param_to_text(field));
    } else {
      o = cmd.add_option(flag, field, help)
              ->check(in_range(static_cast<T>(spec.min), static_cast<T>(spec.max)))
              ->capture_default_str();
    }
    b.appliers.push_back([o, &options, json](const Configuration& c) {
      if (o->count() == 0) copy_param(options, c.pipeline, json);
    });
  });
}

void add_descriptor_flag(CLI::App& cmd, std::string& descriptor, const std::string& help) {
  cmd.add_option("--descriptor", descriptor, help)->check(CLI::IsMember({"mrg", "d2"}))->capture_default_str();
}

void add_databases_flag(CLI::App& cmd, std::vector<std::string>& databases) {
  cmd.add_option("--db", databases, "Database file; repeat to read shards as one database (docs/database.md)")
      ->allow_extra_args(false)
      ->capture_default_str();
}

std::vector<std::filesystem::path> more_databases(const std::vector<std::string>& databases) {
  return {databases.begin() + 1, databases.end()};
}

Progress::Progress(std::string label, std::size_t total)
    : label_(std::move(label)),
      total_(total),
      enabled_(progress_enabled()),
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
