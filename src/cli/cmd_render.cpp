// topomatch render KIND ...: pictures of mu_n, MRGs, part correspondences,
// search sheets, similarity matrices and precision-recall curves
// (docs/rendering.md). Each kind is one call of api/api.h; this file only
// turns flags into its options.

#include <fmt/format.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>

#include "api/api.h"
#include "cli/commands.h"
#include "cli/help_format.h"
#include "cli/match_flags.h"
#include "cli/options.h"
#include "common/error.h"

namespace topomatch::cli {
namespace {

/// Options every kind shares.
struct Common {
  std::string output;
  std::optional<int> width, height;  // unset: the kind's default
  double yaw = 30, pitch = 20;
  bool principal_axes = true;
  double font_size = 0;  // 0: the kind's default
};

using Actions = std::map<const CLI::App*, std::function<void()>>;

// Pictures are PNG only: a name promising another format (out.jpg) is refused before any work.
CLI::Validator png_name() {
  return CLI::Validator(
      [](std::string& name) -> std::string {
        std::string ext = std::filesystem::path(name).extension().string();
        for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        if (ext.empty() || ext == ".png") return {};
        return fmt::format("'{}': pictures are written as PNG only; give a file name ending in .png", name);
      },
      "");
}

void add_common(CLI::App* cmd, Common& c) {
  cmd->add_option("-o,--output", c.output, "PNG file to write")->required()->check(png_name());
  cmd->add_option("--width", c.width, "Picture width in pixels (default depends on the kind)")
      ->check(in_range(1, max_image_side));
  cmd->add_option("--height", c.height, "Picture height in pixels (default depends on the kind)")
      ->check(in_range(1, max_image_side));
  cmd->add_option("--font-size", c.font_size, "Text size in pixels")->check(in_range(0.0, 1000.0));
}

void add_view(CLI::App* cmd, Common& c) {
  cmd->add_option("--yaw", c.yaw, "View direction: degrees around the vertical axis")->capture_default_str();
  cmd->add_option("--pitch", c.pitch, "View direction: degrees above the horizon")->capture_default_str();
  cmd->add_flag("!--no-principal-axes", c.principal_axes,
                "View the mesh as stored instead of turned to its principal axes first");
}

RenderOptions view_options(const Common& c, int default_w, int default_h) {
  RenderOptions o;
  o.width = c.width.value_or(default_w);
  o.height = c.height.value_or(default_h);
  o.yaw_degrees = c.yaw;
  o.pitch_degrees = c.pitch;
  o.principal_axes = c.principal_axes;
  if (c.font_size > 0) o.font_size = c.font_size;
  check_image_size(o.width, o.height, "render");
  return o;
}

// Size and font of a chart (matrix, pr) from the shared flags.
template <class ChartOptions>
ChartOptions chart_options(const Common& c, const char* what) {
  ChartOptions o;
  o.width = c.width.value_or(o.width);
  o.height = c.height.value_or(o.height);
  if (c.font_size > 0) o.font_size = c.font_size;
  check_image_size(o.width, o.height, what);
  return o;
}

void write(const Common& c, const Image& image) {
  write_png(c.output, image);
  std::printf("%s", fmt::format("{}: {} x {} PNG\n", c.output, image.width, image.height).c_str());
  std::fflush(stdout);
}

void add_mu(CLI::App* render, Actions& actions) {
  struct Args {
    std::string mesh;
    std::uint32_t contours = 16;
    bool legend = true;
    std::string color_scale = "unit";
    Common common;
    PipelineOptions pipeline;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = render->add_subcommand(
      "mu", "mu_n on the mesh, red (low) to blue (high), range boundaries as contours, with a colour bar");
  cmd->add_option("MESH", args->mesh, "Mesh file")->required();
  cmd->add_option("--contours", args->contours, "Number K of equal mu_n ranges whose K - 1 boundaries are drawn")
      ->check(in_range(0u, 4096u))
      ->capture_default_str();
  cmd->add_flag("!--no-legend", args->legend, "Leave out the colour bar and its note (the picture as in the paper)");
  cmd->add_option("--color-scale", args->color_scale,
                  "unit: colours mean the same values in every picture; values: stretched over the values present")
      ->check(CLI::IsMember({"unit", "values"}))
      ->capture_default_str();
  add_common(cmd, args->common);
  add_view(cmd, args->common);
  add_pipeline_flags(*cmd, args->pipeline);
  actions[cmd] = [args] {
    const RenderOptions o = view_options(args->common, 800, 600);
    PipelineOptions pipeline = args->pipeline;
    pipeline.on_stage = stage_progress(args->mesh);
    ScalarPictureOptions picture;
    picture.legend = args->legend;
    picture.scale = args->color_scale == "values" ? ColorScale::values : ColorScale::unit;
    const Image image = api::picture_mu(args->mesh, args->contours, o, pipeline, picture);
    end_stage_progress();
    write(args->common, image);
  };
}

void add_mrg(CLI::App* render, Actions& actions) {
  struct Args {
    std::string mesh;
    std::uint32_t level = 3;
    Common common;
    PipelineOptions pipeline;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = render->add_subcommand("mrg", "One MRG level over the mesh: tinted T-sets, R-nodes and R-edges");
  cmd->add_option("MESH", args->mesh, "Mesh file")->required();
  cmd->add_option("--level", args->level, "Level to draw: 0 (coarsest) to rnum - 1 (finest)")
      ->check(in_range(0u, 15u))
      ->capture_default_str();
  add_common(cmd, args->common);
  add_view(cmd, args->common);
  add_pipeline_flags(*cmd, args->pipeline);
  actions[cmd] = [args] {
    const RenderOptions o = view_options(args->common, 800, 600);
    PipelineOptions pipeline = args->pipeline;
    pipeline.on_stage = stage_progress(args->mesh);
    const Image image = api::picture_mrg(args->mesh, args->level, o, pipeline);
    end_stage_progress();
    write(args->common, image);
  };
}

void add_parts(CLI::App* render, Actions& actions) {
  struct Args {
    std::string a, b;
    Common common;
    PipelineOptions pipeline;
    MatchOptions match;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = render->add_subcommand("parts", "Two meshes side by side, matched parts in the same colour");
  cmd->add_option("A", args->a, "First mesh file")->required();
  cmd->add_option("B", args->b, "Second mesh file")->required();
  add_common(cmd, args->common);
  add_view(cmd, args->common);
  add_pipeline_flags(*cmd, args->pipeline);
  add_match_flags(*cmd, args->match);
  actions[cmd] = [args] {
    const RenderOptions o = view_options(args->common, 1200, 600);
    write(args->common, api::picture_parts(args->a, args->b, o, args->pipeline, args->match));
  };
}

void add_sheet(CLI::App* render, Actions& actions) {
  struct Args {
    std::string query, db, list, descriptor = "mrg";
    std::size_t k = 10;  // as search
    int columns = 4;
    Common common;
    MatchOptions match;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = render->add_subcommand("sheet", "A search result sheet: the query and its top k with similarities");
  cmd->add_option("QUERY", args->query, "Mesh file, or the name of a model in the database")->required();
  auto* db_opt = cmd->add_option("--db", args->db, "Database to search");
  auto* list_opt =
      cmd->add_option("--list", args->list, "Instead of --db: a TSV of result mesh paths and similarities");
  db_opt->excludes(list_opt);
  cmd->add_option("-k", args->k, "Number of results")->check(in_range<std::size_t>(1))->capture_default_str();
  cmd->add_option("--columns", args->columns, "Results per row")->check(in_range(1, 1000))->capture_default_str();
  add_descriptor_flag(*cmd, args->descriptor, "Descriptor to compare (with --db)");
  add_common(cmd, args->common);
  add_view(cmd, args->common);
  add_match_flags(*cmd, args->match);
  actions[cmd] = [args] {
    if (args->db.empty() == args->list.empty()) throw InputError("render sheet: give one of --db or --list");
    api::SheetPictureOptions o;
    o.query = args->query;
    o.database = args->db;
    o.list = args->list;
    o.descriptor = parse_descriptor(args->descriptor);
    o.k = args->k;
    o.match = args->match;
    o.sheet.columns = args->columns;
    o.sheet.view = view_options(args->common, 1100, 800);
    write(args->common, api::picture_sheet(o));
  };
}

void add_matrix(CLI::App* render, Actions& actions) {
  struct Args {
    std::string db, matrix, classes, descriptor = "mrg", title;
    double floor = 0.75;
    Common common;
    MatchOptions match;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = render->add_subcommand("matrix", "A similarity matrix, darker = more similar, class dividers");
  auto* db_opt = cmd->add_option("--db", args->db, "Database to compare all pairs of");
  auto* m_opt = cmd->add_option("--matrix", args->matrix,
                                "Matrix file from `topomatch matrix` (TSV; PSB or SHREC with --classes)");
  db_opt->excludes(m_opt);
  cmd->add_option("--classes", args->classes, "PSB .cla classification: orders models by class, draws dividers");
  cmd->add_option("--floor", args->floor, "Similarities below this are white (paper Figure 15: 0.75)")
      ->capture_default_str();
  add_descriptor_flag(*cmd, args->descriptor, "Descriptor to compare (with --db)");
  cmd->add_option("--title", args->title, "Title drawn above the matrix");
  add_common(cmd, args->common);
  add_match_flags(*cmd, args->match);
  actions[cmd] = [args] {
    if (args->db.empty() == args->matrix.empty()) throw InputError("render matrix: give one of --db or --matrix");
    api::MatrixPictureOptions o;
    o.picture = chart_options<MatrixOptions>(args->common, "render matrix");
    o.picture.floor = args->floor;
    o.picture.title = args->title;
    o.matrix = args->matrix;
    o.database = args->db;
    o.descriptor = parse_descriptor(args->descriptor);
    o.classes = args->classes;
    o.match = args->match;
    write(args->common, api::picture_matrix(o));
  };
}

void add_pr(CLI::App* render, Actions& actions) {
  struct Args {
    std::vector<std::string> inputs, labels;
    std::string title = "Precision-recall";
    Common common;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = render->add_subcommand("pr", "Precision-recall curves from `topomatch eval --json` outputs");
  cmd->add_option("RESULTS", args->inputs, "eval --json outputs (or --pr-out TSVs), one curve each")->required();
  cmd->add_option("--label", args->labels, "Curve labels, one per input (default: file name and descriptor)");
  cmd->add_option("--title", args->title, "Title")->capture_default_str();
  add_common(cmd, args->common);
  actions[cmd] = [args] {
    PrOptions o = chart_options<PrOptions>(args->common, "render pr");
    o.title = args->title;
    write(args->common, api::picture_pr(args->inputs, args->labels, o));
  };
}

}  // namespace

void add_render_command(CLI::App& app, Registry& registry) {
  CLI::App* render = app.add_subcommand("render", "Draw pictures (PNG): mu, mrg, parts, sheet, matrix, pr");
  render->require_subcommand(1);
  auto actions = std::make_shared<Actions>();
  add_mu(render, *actions);
  add_mrg(render, *actions);
  add_parts(render, *actions);
  add_sheet(render, *actions);
  add_matrix(render, *actions);
  add_pr(render, *actions);
  registry[render] = [render, actions] {
    for (const CLI::App* sub : render->get_subcommands()) actions->at(sub)();
  };
}

}  // namespace topomatch::cli
