// How mu_n moves between a generated articulated figure's rest pose and its
// poses (mesh/articulated.h, one tessellation: vertex i of a pose is vertex i
// of the rest mesh), and how much of that is a global scale or shift that a
// different normalisation of mu could remove (issue 12, idea a). For every
// pose, x = rest mu_n and y = pose mu_n of each original vertex (the pipeline's
// per-vertex mu_n, Mrg::vertex_mu_n; the default preset's pipeline), weighted
// by the rest mesh's vertex areas:
//   - drift: mean |y - x|;
//   - scale fit: mean |y - a x| with the least-squares a (pose by pose);
//   - affine fit: mean |y - (a x + b)|;
// and, for normalisations that divide mu_n by a statistic s of its own
// distribution on each mesh (every (mu - min) / X is such a scaling), the
// drift and the share of area that keeps its range at level 3 and at the
// finest level (the bound of docs/articulated.md, "Correspondence accuracy").
// Prints figures; never a pass/fail verdict. docs/matching.md section 16.
//
//   bench_mu_drift [--seed N] [--poses N]

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/error.h"
#include "db/preset.h"
#include "mesh/articulated.h"
#include "reeb/pipeline.h"

using namespace topomatch;

namespace {

struct PerMesh {
  std::vector<double> mu_n;   // original vertices
  std::vector<double> stats;  // one per normalisation
};

// Area-weighted quantile q of v over the pipeline mesh's vertices.
double quantile(const std::vector<double>& v, const std::vector<double>& w, double q) {
  std::vector<std::size_t> order(v.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return v[a] < v[b] || (v[a] == v[b] && a < b); });
  double total = 0;
  for (double x : w) total += x;
  double acc = 0;
  for (std::size_t i : order) {
    acc += w[i];
    if (acc >= q * total) return v[i];
  }
  return v[order.back()];
}

const char* const k_names[] = {"paper (s = 1)", "max mu_n", "q 0.99", "q 0.95", "q 0.90", "2 x area mean"};
constexpr std::size_t k_count = 6;

PerMesh measure(const TriMesh& mesh, const PipelineOptions& p) {
  const PipelineResult r = build_mrg_from_mesh(mesh, p);
  const std::vector<double>& mn = r.mrg.vertex_mu_n;
  const std::vector<double> w = vertex_areas(r.mesh);
  PerMesh out;
  out.mu_n.assign(mn.begin(), mn.begin() + static_cast<std::ptrdiff_t>(mesh.vertex_count()));
  double mean = 0, total = 0;
  for (std::size_t i = 0; i < mn.size(); ++i) mean += w[i] * mn[i], total += w[i];
  out.stats = {1.0,
               *std::max_element(mn.begin(), mn.end()),
               quantile(mn, w, 0.99),
               quantile(mn, w, 0.95),
               quantile(mn, w, 0.90),
               2 * mean / total};
  return out;
}

int range_of(double x, int ranges) {
  return std::min(ranges - 1, static_cast<int>(std::floor(std::min(x, 1.0) * ranges)));
}

}  // namespace

int main(int argc, char** argv) try {
  ArticulatedOptions ao;
  ao.seed = 11;
  ao.poses_per_class = 10;
  ao.tessellations = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    if (i + 1 >= argc) throw InputError(f + " needs a value");
    if (f == "--seed") ao.seed = std::stoull(argv[++i]);
    else if (f == "--poses") ao.poses_per_class = static_cast<unsigned>(std::stoul(argv[++i]));
    else throw InputError("unknown flag " + f);
  }
  PipelineOptions p = preset_configuration(default_preset).pipeline;
  p.keep_parts = true;
  const ArticulatedCollection col = make_articulated_collection(ao);
  const std::size_t classes = col.rest_meshes.size(), shapes = col.shapes.size();
  std::vector<PerMesh> m(classes + shapes);
  tbb::parallel_for(std::size_t{0}, m.size(), [&](std::size_t i) {
    m[i] = measure(i < classes ? col.rest_meshes[i] : col.shapes[i - classes].mesh, p);
  });
  const int finest = 1 << (p.rnum - 1);
  double drift = 0, scale = 0, affine = 0;
  std::vector<double> nd(k_count, 0.0), keep3(k_count, 0.0), keep6(k_count, 0.0), spread(k_count, 0.0);
  for (std::size_t k = 0; k < shapes; ++k) {
    const std::size_t c = col.shapes[k].group.index();
    const PerMesh& rest = m[c];
    const PerMesh& pose = m[classes + k];
    const std::vector<double> w = vertex_areas(col.rest_meshes[c]);
    double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t v = 0; v < w.size(); ++v) {
      const double x = rest.mu_n[v], y = pose.mu_n[v];
      sw += w[v], sx += w[v] * x, sy += w[v] * y, sxx += w[v] * x * x, sxy += w[v] * x * y;
    }
    const double a0 = sxy / sxx;
    const double a = (sw * sxy - sx * sy) / (sw * sxx - sx * sx), b = (sy - a * sx) / sw;
    double d = 0, ds = 0, da = 0;
    for (std::size_t v = 0; v < w.size(); ++v) {
      const double x = rest.mu_n[v], y = pose.mu_n[v];
      d += w[v] * std::abs(y - x), ds += w[v] * std::abs(y - a0 * x), da += w[v] * std::abs(y - a * x - b);
    }
    drift += d / sw, scale += ds / sw, affine += da / sw;
    for (std::size_t n = 0; n < k_count; ++n) {
      double dn = 0, k3 = 0, k6 = 0;
      for (std::size_t v = 0; v < w.size(); ++v) {
        const double x = rest.mu_n[v] / rest.stats[n], y = pose.mu_n[v] / pose.stats[n];
        dn += w[v] * std::abs(std::min(y, 1.0) - std::min(x, 1.0));
        k3 += w[v] * (range_of(x, 8) == range_of(y, 8));
        k6 += w[v] * (range_of(x, finest) == range_of(y, finest));
      }
      nd[n] += dn / sw, keep3[n] += k3 / sw, keep6[n] += k6 / sw;
      spread[n] += std::abs(std::log(pose.stats[n] / rest.stats[n]));
    }
  }
  const double ns = static_cast<double>(shapes);
  fmt::print("seed {}, {} poses x {} characters (area-weighted means over original vertices and poses)\n", ao.seed,
             ao.poses_per_class, classes);
  fmt::print("mu_n drift |pose - rest|: {:.4f}; after a per-pose scale fit {:.4f}; after an affine fit {:.4f}\n",
             drift / ns, scale / ns, affine / ns);
  fmt::print("{:<16} {:>8} {:>12} {:>12} {:>12}\n", "normalisation", "drift", "keeps lvl 3", "keeps finest",
             "|log s ratio|");
  for (std::size_t n = 0; n < k_count; ++n)
    fmt::print("{:<16} {:>8.4f} {:>12.4f} {:>12.4f} {:>12.4f}\n", k_names[n], nd[n] / ns, keep3[n] / ns, keep6[n] / ns,
               spread[n] / ns);
  return 0;
} catch (const std::exception& e) {
  fmt::print(stderr, "bench_mu_drift: {}\n", e.what());
  return 1;
}
