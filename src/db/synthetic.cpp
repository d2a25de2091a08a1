#include "db/synthetic.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "mesh/generate.h"
#include "reeb/build.h"

namespace topomatch {
namespace {

double unit(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

Vec3 random_direction(std::mt19937_64& rng) {
  for (;;) {
    Vec3 v{2 * unit(rng) - 1, 2 * unit(rng) - 1, 2 * unit(rng) - 1};
    double n = norm(v);
    if (n > 0.1 && n <= 1) return v * (1 / n);
  }
}

}  // namespace

Mrg synthetic_mrg(std::uint64_t index, const SyntheticMrgOptions& options) {
  const std::uint32_t cls = options.classes == 0 ? 0 : std::uint32_t(index % options.classes);
  // The class fixes 1 to 5 "limb" directions and their weights; the model
  // perturbs them. mu(v) = sum of weight * distance to each direction's tip,
  // like the integral of distance of a shape with that many extremities.
  std::mt19937_64 class_rng(0x5eed0000ull + cls);
  const unsigned limbs = 1 + unsigned(class_rng() % 5);
  std::vector<Vec3> tips;
  std::vector<double> weights;
  for (unsigned i = 0; i < limbs; ++i) {
    tips.push_back(random_direction(class_rng));
    weights.push_back(0.5 + unit(class_rng));
  }
  std::mt19937_64 rng(0xabcdef12ull ^ (index * 0x9e3779b97f4a7c15ull));
  for (unsigned i = 0; i < limbs; ++i) {
    tips[i] = tips[i] + random_direction(rng) * options.jitter;
    tips[i] = tips[i] * (1 / norm(tips[i]));
    weights[i] *= 1 + options.jitter * (2 * unit(rng) - 1);
  }
  TriMesh mesh = make_icosphere(options.subdivisions);
  std::vector<double> mu(mesh.vertex_count());
  for (std::size_t v = 0; v < mu.size(); ++v) {
    double s = 0;
    for (unsigned i = 0; i < limbs; ++i) s += weights[i] * std::exp(-4 * distance(mesh.positions[v], tips[i]));
    mu[v] = s;
  }
  auto [lo, hi] = std::minmax_element(mu.begin(), mu.end());
  double min = *lo, span = *hi - *lo;
  for (double& x : mu) x = span > 0 ? std::clamp((x - min) / span, 0.0, 1.0) : 0.0;
  MrgOptions mo;
  mo.rnum = options.rnum;
  mo.keep_parts = false;
  return build_mrg(mesh, mu, mo);
}

}  // namespace topomatch
