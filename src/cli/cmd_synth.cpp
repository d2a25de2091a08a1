// topomatch synth OUTDIR: a labelled collection of generated shapes with its .cla file.

#include <fmt/format.h>

#include "cli/commands.h"
#include "mesh/synth.h"

namespace topomatch::cli {

void add_synth_command(CLI::App& app, Registry& registry) {
  struct Args {
    std::string dir;
    SynthOptions options;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "synth", "Write a labelled collection of generated shapes (OFF files and classes.cla)");
  cmd->add_option("OUTDIR", args->dir, "Folder to write into (created if needed)")->required();
  cmd->add_option("--seed", args->options.seed, "Random seed: the same seed gives the same files")
      ->capture_default_str();
  cmd->add_option("--per-class", args->options.instances_per_class, "Shapes per class")
      ->check(CLI::Range(1u, 1000u))
      ->capture_default_str();
  cmd->add_option("--detail", args->options.detail, "Tessellation detail factor")
      ->check(CLI::Range(0.5, 4.0))
      ->capture_default_str();
  registry[cmd] = [args] {
    SynthCollection collection = make_synth_collection(args->options);
    write_synth_collection(args->dir, collection);
    fmt::print("{} shapes in {} classes written to {} (classes.cla)\n", collection.shapes.size(),
               collection.class_names.size(), args->dir);
  };
}

}  // namespace topomatch::cli
