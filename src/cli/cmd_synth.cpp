// topomatch synth OUTDIR: a labelled collection of generated shapes with its .cla file;
// with --articulated, posed skeletal figures with a vertex-correspondence file.

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/help_format.h"
#include "mesh/articulated.h"
#include "mesh/synth.h"

namespace topomatch::cli {

void add_synth_command(CLI::App& app, Registry& registry) {
  struct Args {
    std::string dir;
    SynthOptions options;
    bool articulated = false;
    ArticulatedOptions articulated_options;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd =
      app.add_subcommand("synth", "Write a labelled collection of generated shapes (OFF files and classes.cla)");
  cmd->add_option("OUTDIR", args->dir, "Folder to write into (created if needed)")->required();
  cmd->add_option("--seed", args->options.seed, "Random seed: the same seed gives the same files")
      ->capture_default_str();
  CLI::Option* per_class = cmd->add_option("--per-class", args->options.instances_per_class, "Shapes per class")
                               ->check(in_range(1u, 1000u))
                               ->capture_default_str();
  cmd->add_option("--detail", args->options.detail, "Tessellation detail factor")
      ->check(in_range(0.5, 4.0))
      ->capture_default_str();
  CLI::Option* articulated = cmd->add_flag(
      "--articulated", args->articulated,
      "Posed skeletal figures (8 or 17 characters) instead, plus correspondence.tsv (docs/articulated.md)");
  cmd->add_option("--poses", args->articulated_options.poses_per_class, "Poses per character (with --articulated)")
      ->check(in_range(1u, 1000u))
      ->needs(articulated)
      ->capture_default_str();
  cmd->add_option("--tessellations", args->articulated_options.tessellations,
                  "Rest meshes per character at different resolutions (with --articulated)")
      ->check(in_range(1u, 4u))
      ->needs(articulated)
      ->capture_default_str();
  cmd->add_option("--characters", args->articulated_options.characters,
                  "basic (the first 8), all (17: also bipeds, quadrupeds, a centaur and a hand that share a "
                  "topology with them), or names separated by commas (with --articulated)")
      ->needs(articulated)
      ->capture_default_str();
  cmd->add_option("--holes", args->articulated_options.holes,
                  "Small holes per posed figure: triangles removed, vertex ids kept (with --articulated)")
      ->check(in_range(0u, 50u))
      ->needs(articulated)
      ->capture_default_str();
  cmd->add_option("--hole-size", args->articulated_options.hole_size,
                  "Largest share of the surface area one hole removes; each draws from [size/4, size] (with "
                  "--articulated)")
      ->check(in_range(0.0005, 0.05))
      ->needs(articulated)
      ->capture_default_str();
  cmd->add_option("--pose-scale", args->articulated_options.pose_scale,
                  "Multiplies every joint's limits: larger poses (with --articulated)")
      ->check(in_range(0.25, 2.0))
      ->needs(articulated)
      ->capture_default_str();
  cmd->add_option("--noise", args->articulated_options.noise,
                  "Gaussian vertex noise, sigma as a share of the mean edge length (with --articulated)")
      ->check(in_range(0.0, 0.5))
      ->needs(articulated)
      ->capture_default_str();
  per_class->excludes(articulated);
  registry[cmd] = [args] {
    if (args->articulated) {
      ArticulatedOptions o = args->articulated_options;
      o.seed = args->options.seed;
      o.detail = args->options.detail;
      ArticulatedCollection collection = make_articulated_collection(o);
      write_articulated_collection(args->dir, collection);
      fmt::print("{} posed figures of {} characters written to {} (classes.cla, correspondence.tsv)\n",
                 collection.shapes.size(), collection.class_names.size(), args->dir);
      return;
    }
    SynthCollection collection = make_synth_collection(args->options);
    write_synth_collection(args->dir, collection);
    fmt::print("{} shapes in {} classes written to {} (classes.cla)\n", collection.shapes.size(),
               collection.class_names.size(), args->dir);
  };
}

}  // namespace topomatch::cli
