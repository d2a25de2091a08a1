// Articulated collection: watertight posed figures, shared vertex ids per
// group, near-isometric poses, PSB .cla and correspondence.tsv, determinism.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <queue>
#include <set>
#include <sstream>
#include <string>

#include "common/error.h"
#include "mesh/articulated.h"
#include "mesh/clean.h"
#include "mesh/components.h"
#include "mesh/io.h"
#include "testing/testing.h"

namespace topomatch {
namespace {

// A smaller collection than the default, built once: 3 poses x 2 tessellations.
const ArticulatedCollection& small_collection() {
  static const ArticulatedCollection c = [] {
    ArticulatedOptions o;
    o.poses_per_class = 4;
    o.tessellations = 2;
    o.detail = 0.6;
    return make_articulated_collection(o);
  }();
  return c;
}

long euler_characteristic(const TriMesh& m) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
  return long(m.vertex_count()) - long(edges.size()) + long(m.triangle_count());
}

double signed_volume(const TriMesh& m) {
  double v = 0;
  for (const Triangle& t : m.triangles) v += dot(m.positions[t[0]], cross(m.positions[t[1]], m.positions[t[2]])) / 6;
  return v;
}

// Dijkstra along mesh edges from `source`: lengths of shortest edge paths.
std::vector<double> edge_path_lengths(const TriMesh& m, std::uint32_t source) {
  std::vector<std::vector<std::uint32_t>> neighbours(m.vertex_count());
  for (const Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) neighbours[t[k]].push_back(t[(k + 1) % 3]);
  std::vector<double> d(m.vertex_count(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  d[source] = 0;
  queue.push({0, source});
  while (!queue.empty()) {
    const auto [dv, v] = queue.top();
    queue.pop();
    if (dv > d[v]) continue;
    for (std::uint32_t u : neighbours[v])
      if (double du = dv + distance(m.positions[v], m.positions[u]); du < d[u]) d[u] = du, queue.push({du, u});
  }
  return d;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Articulated, EveryFigureIsOneClosedOrientedGenusZeroSurface) {
  const ArticulatedCollection& c = small_collection();
  const std::vector<std::string> names = {"biped",    "hand", "quadruped", "octopus",
                                          "starfish", "bird", "snake",     "insect"};
  EXPECT_EQ(std::set<std::string>(c.class_names.begin(), c.class_names.end()),
            std::set<std::string>(names.begin(), names.end()));
  ASSERT_EQ(c.shapes.size(), 32u);
  for (std::size_t i = 0; i < c.shapes.size(); ++i) {
    const TriMesh& m = c.shapes[i].mesh;
    EXPECT_EQ(c.shapes[i].class_name, c.class_names[i / 4]);
    EXPECT_TRUE(testing::closed_and_oriented(m)) << i;
    EXPECT_EQ(euler_characteristic(m), 2) << i;
    EXPECT_EQ(connected_components(m).count, 1u) << i;
    EXPECT_GT(signed_volume(m), 0) << i;  // outward normals
    const CleanResult clean = clean_mesh(m);
    EXPECT_EQ(clean.welded_vertices + clean.dropped_triangles + clean.unreferenced_vertices, 0u) << i;
    EXPECT_GE(m.vertex_count(), 1000u) << i;
    EXPECT_LE(m.vertex_count(), 12000u) << i;
  }
}

TEST(Articulated, PosesOfAGroupShareVertexIdsAndTrianglesOfTheirRestMesh) {
  const ArticulatedCollection& c = small_collection();
  ASSERT_EQ(c.rest_meshes.size(), 16u);
  std::map<std::string, std::set<std::size_t>> vertex_counts;
  for (std::size_t i = 0; i < c.shapes.size(); ++i) {
    const ArticulatedShape& s = c.shapes[i];
    EXPECT_EQ(s.pose, i % 4);
    EXPECT_EQ(s.tessellation, s.pose % 2);
    EXPECT_EQ(s.group.index(), (i / 4) * 2 + s.tessellation);
    const TriMesh& rest = c.rest_meshes[s.group.index()];
    EXPECT_EQ(s.mesh.vertex_count(), rest.vertex_count()) << i;
    EXPECT_EQ(s.mesh.triangles, rest.triangles) << i;
    vertex_counts[s.class_name].insert(s.mesh.vertex_count());
  }
  for (const auto& [name, counts] : vertex_counts) EXPECT_EQ(counts.size(), 2u) << name;  // two tessellations
}

// Skinning bends the figure without stretching it: surface area, volume,
// edge lengths and edge-path distances stay close to the rest mesh's, while distances between far
// apart vertices do change (the figure is posed, not just moved).
TEST(Articulated, PosesAreNearIsometricButNotRigid) {
  const ArticulatedCollection& c = small_collection();
  for (std::size_t i = 0; i < c.shapes.size(); ++i) {
    const TriMesh& m = c.shapes[i].mesh;
    const TriMesh& rest = c.rest_meshes[c.shapes[i].group.index()];
    EXPECT_NEAR(surface_area(m) / surface_area(rest), 1.0, 0.05) << i;
    EXPECT_NEAR(signed_volume(m) / signed_volume(rest), 1.0, 0.08) << i;
    double worst_triangle = 1e9;
    std::vector<double> change;  // relative edge-length change, every edge of every triangle
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      worst_triangle = std::min(worst_triangle, triangle_area(m, t) / triangle_area(rest, t));
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = m.triangles[t][k], b = m.triangles[t][(k + 1) % 3];
        change.push_back(
            std::abs(distance(m.positions[a], m.positions[b]) / distance(rest.positions[a], rest.positions[b]) - 1));
      }
    }
    double mean = 0;
    for (double x : change) mean += x / double(change.size());
    std::nth_element(change.begin(), change.begin() + change.size() / 2, change.end());
    EXPECT_LT(change[change.size() / 2], 0.06) << i;  // skin stretches at the joints only ...
    EXPECT_LT(mean, 0.1) << i;                        // ... and moderately
    // Shortest paths along the edges from a few vertices change little: near-isometric.
    double geodesic = 0;
    std::size_t pairs = 0;
    for (std::uint32_t source = 0; source < m.vertex_count(); source += std::uint32_t(m.vertex_count() / 4)) {
      const std::vector<double> before = edge_path_lengths(rest, source), after = edge_path_lengths(m, source);
      const double far = *std::max_element(before.begin(), before.end());
      for (std::size_t v = 0; v < before.size(); ++v)
        if (before[v] > 0.1 * far) geodesic += std::abs(after[v] / before[v] - 1), ++pairs;
    }
    EXPECT_LT(geodesic / double(pairs), 0.06) << i;
    EXPECT_GT(worst_triangle, 0.02) << i;  // no triangle collapses at a bent joint
    // Largest change of a Euclidean distance among a fixed sample of vertex pairs.
    double bent = 0;
    const std::size_t n = m.vertex_count(), step = n / 40;
    for (std::size_t a = 0; a < n; a += step)
      for (std::size_t b = a + step; b < n; b += step)
        bent = std::max(
            bent, std::abs(distance(m.positions[a], m.positions[b]) - distance(rest.positions[a], rest.positions[b])) /
                      bounding_box_diagonal(rest));
    EXPECT_GT(bent, 0.02) << i;
  }
}

// Area-weighted histogram of vertex distances to the area centroid, in units
// of sqrt(area): a scale-free signature of a rest shape.
std::vector<double> radial_histogram(const TriMesh& m) {
  const std::vector<double> area = vertex_areas(m);
  const double total = surface_area(m), unit = std::sqrt(total);
  Vec3 centre{0, 0, 0};
  for (std::size_t v = 0; v < m.vertex_count(); ++v) centre = centre + m.positions[v] * (area[v] / total);
  std::vector<double> h(16, 0.0);
  for (std::size_t v = 0; v < m.vertex_count(); ++v)
    h[std::min<std::size_t>(15, std::size_t(distance(m.positions[v], centre) / unit * 16))] += area[v] / total;
  return h;
}

TEST(Articulated, CharactersDifferInShapeNotOnlyInPose) {
  const ArticulatedCollection& c = small_collection();
  std::vector<std::vector<double>> signature;
  for (std::size_t cls = 0; cls < c.class_names.size(); ++cls)
    signature.push_back(radial_histogram(c.rest_meshes[cls * 2 + 1]));
  for (std::size_t a = 0; a < signature.size(); ++a)
    for (std::size_t b = a + 1; b < signature.size(); ++b) {
      double l1 = 0;
      for (std::size_t k = 0; k < 16; ++k) l1 += std::abs(signature[a][k] - signature[b][k]);
      EXPECT_GT(l1, 0.2) << c.class_names[a] << " " << c.class_names[b];
    }
}

TEST(Articulated, WritesOffFilesClassFileAndCorrespondence) {
  ArticulatedOptions o;
  o.poses_per_class = 3;
  o.tessellations = 2;
  o.detail = 0.5;
  const ArticulatedCollection c = make_articulated_collection(o);
  const auto dir = testing::scratch_dir() / "articulated";
  write_articulated_collection(dir, c);
  std::ifstream cla(dir / "classes.cla");
  std::string magic;
  int version = 0, classes = 0, models = 0;
  cla >> magic >> version >> classes >> models;
  EXPECT_EQ(magic, "PSB");
  EXPECT_EQ(version, 1);
  EXPECT_EQ(classes, 8);
  EXPECT_EQ(models, 24);
  for (int k = 0; k < classes; ++k) {
    std::string name, parent;
    int n = 0;
    cla >> name >> parent >> n;
    EXPECT_EQ(name, c.class_names[k]);
    EXPECT_EQ(n, 3);
    for (int j = 0; j < n; ++j) {
      int id = 0;
      cla >> id;
      EXPECT_EQ(id, 3 * k + j + 1);
    }
  }
  std::ifstream tsv(dir / "correspondence.tsv");
  std::string line;
  std::getline(tsv, line);
  EXPECT_EQ(line, "# topomatch articulated correspondence 1");
  std::getline(tsv, line);
  EXPECT_EQ(line, "model\tclass\tgroup\trest_model\tpose\ttessellation\tvertices\ttriangles");
  for (int i = 0; i < 24; ++i) {
    std::size_t model = 0, group = 0, rest_model = 0, pose = 0, tessellation = 0, vertices = 0, triangles = 0;
    std::string name;
    ASSERT_TRUE(tsv >> model >> name >> group >> rest_model >> pose >> tessellation >> vertices >> triangles);
    const ArticulatedShape& s = c.shapes[i];
    EXPECT_EQ(model, std::size_t(i + 1));
    EXPECT_EQ(name, s.class_name);
    EXPECT_EQ(group, s.group.index());
    EXPECT_EQ(rest_model, std::size_t(3 * (i / 3) + 1 + (s.pose % 2)));  // the first pose of its tessellation
    EXPECT_EQ(c.shapes[rest_model - 1].group, s.group);
    EXPECT_EQ(vertices, s.mesh.vertex_count());
    EXPECT_EQ(triangles, s.mesh.triangle_count());
    const TriMesh m = load_mesh(dir / (std::to_string(i + 1) + ".off"));
    EXPECT_EQ(m.positions, s.mesh.positions);
    EXPECT_EQ(m.triangles, s.mesh.triangles);
  }
  std::string extra;
  EXPECT_FALSE(tsv >> extra);
}

TEST(Articulated, SameSeedSameBytesOtherSeedOtherPoses) {
  ArticulatedOptions o;
  o.poses_per_class = 2;
  o.tessellations = 1;
  o.detail = 0.5;
  const auto a = testing::scratch_dir() / "a", b = a.parent_path() / "b";
  const ArticulatedCollection x = make_articulated_collection(o);
  write_articulated_collection(a, x);
  write_articulated_collection(b, make_articulated_collection(o));
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(a)) {
    EXPECT_EQ(slurp(entry.path()), slurp(b / entry.path().filename())) << entry.path();
    ++files;
  }
  EXPECT_EQ(files, 18u);  // 16 meshes, classes.cla, correspondence.tsv
  ArticulatedOptions other = o;
  other.seed = 2;
  const ArticulatedCollection y = make_articulated_collection(other);
  for (std::size_t i = 0; i < x.shapes.size(); ++i) {
    EXPECT_NE(x.shapes[i].mesh.positions, y.shapes[i].mesh.positions) << i;
    EXPECT_EQ(x.shapes[i].mesh.triangles, y.shapes[i].mesh.triangles)
        << i;  // the rest meshes do not depend on the seed
  }
  // A pose does not depend on how many poses the collection has.
  ArticulatedOptions more = o;
  more.poses_per_class = 3;
  EXPECT_EQ(make_articulated_collection(more).shapes[3].mesh.positions, x.shapes[2].mesh.positions);
}

// The collection of `o` built again on one thread has the same meshes.
void expect_same_on_one_thread(const ArticulatedOptions& o) {
  const ArticulatedCollection parallel = make_articulated_collection(o);
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const ArticulatedCollection serial = make_articulated_collection(o);
  ASSERT_EQ(serial.shapes.size(), parallel.shapes.size());
  for (std::size_t i = 0; i < serial.shapes.size(); ++i) {
    EXPECT_EQ(serial.shapes[i].mesh.positions, parallel.shapes[i].mesh.positions) << i;
    EXPECT_EQ(serial.shapes[i].mesh.triangles, parallel.shapes[i].mesh.triangles) << i;
  }
}

TEST(Articulated, SameCollectionOnOneThread) {
  ArticulatedOptions o;
  o.poses_per_class = 2;
  o.tessellations = 2;
  o.detail = 0.5;
  expect_same_on_one_thread(o);
}

// The characters of "all" that share a topology with a basic one: every
// figure is still one closed genus-0 surface, the basic eight come first and
// are the same bit for bit as in "basic", and a list of names picks those
// characters with the same poses as in "all".
TEST(Articulated, AllCharactersKeepTheBasicEightAndAreClosedSurfaces) {
  const std::vector<std::string> names = articulated_character_names();
  ASSERT_EQ(names.size(), 17u);
  ArticulatedOptions o;
  o.poses_per_class = 1;
  o.tessellations = 1;
  o.detail = 0.5;
  const ArticulatedCollection basic = make_articulated_collection(o);
  o.characters = "all";
  const ArticulatedCollection all = make_articulated_collection(o);
  EXPECT_EQ(all.class_names, names);
  ASSERT_EQ(all.shapes.size(), 17u);
  for (std::size_t i = 0; i < basic.shapes.size(); ++i) {
    EXPECT_EQ(all.shapes[i].mesh.positions, basic.shapes[i].mesh.positions) << i;
    EXPECT_EQ(all.shapes[i].mesh.triangles, basic.shapes[i].mesh.triangles) << i;
  }
  for (std::size_t i = 8; i < all.shapes.size(); ++i) {
    const TriMesh& m = all.shapes[i].mesh;
    EXPECT_TRUE(testing::closed_and_oriented(m)) << names[i];
    EXPECT_EQ(euler_characteristic(m), 2) << names[i];
    EXPECT_EQ(connected_components(m).count, 1u) << names[i];
    EXPECT_GT(signed_volume(m), 0) << names[i];
    EXPECT_GE(m.vertex_count(), 1000u) << names[i];
  }
  o.characters = "cat,biped";
  const ArticulatedCollection two = make_articulated_collection(o);
  EXPECT_EQ(two.class_names, (std::vector<std::string>{"cat", "biped"}));
  EXPECT_EQ(two.shapes[0].mesh.positions, all.shapes[12].mesh.positions);
  EXPECT_EQ(two.shapes[1].mesh.positions, all.shapes[0].mesh.positions);
  // Figures of one topology still differ in shape (proportions, thickness).
  std::vector<std::vector<double>> signature;
  for (const TriMesh& rest : all.rest_meshes) signature.push_back(radial_histogram(rest));
  for (const auto& group : std::vector<std::vector<std::size_t>>{{0, 8, 9, 10}, {1, 11, 12, 13, 14}, {4, 16}})
    for (std::size_t a : group)
      for (std::size_t b : group) {
        if (b <= a) continue;
        double l1 = 0;
        for (std::size_t k = 0; k < 16; ++k) l1 += std::abs(signature[a][k] - signature[b][k]);
        EXPECT_GT(l1, 0.1) << names[a] << " " << names[b];
      }
}

std::size_t unused_vertices(const TriMesh& m) {
  std::vector<char> used(m.vertex_count(), 0);
  for (const Triangle& t : m.triangles)
    for (std::uint32_t v : t) used[v] = 1;
  return std::size_t(std::count(used.begin(), used.end(), 0));
}

// Holes remove triangles only: vertex ids and positions stay, the triangles
// are a subset of the rest mesh's, each hole is a small disk (the used part is
// one connected surface with V - E + F = 2 - holes and a manifold boundary).
// Noise moves vertices by about the requested share of an edge and changes
// no triangle. Neither changes the pose.
TEST(Articulated, HolesAndNoiseKeepVertexIdsAndPoses) {
  ArticulatedOptions o;
  o.poses_per_class = 2;
  o.tessellations = 1;
  o.detail = 0.6;
  o.characters = "biped,hand,horse,long_hand";
  const ArticulatedCollection plain = make_articulated_collection(o);
  o.holes = 4;
  const ArticulatedCollection holed = make_articulated_collection(o);
  o.noise = 0.1;
  const ArticulatedCollection rough = make_articulated_collection(o);
  for (std::size_t i = 0; i < plain.shapes.size(); ++i) {
    const TriMesh &p = plain.shapes[i].mesh, &h = holed.shapes[i].mesh, &r = rough.shapes[i].mesh;
    EXPECT_EQ(h.positions, p.positions) << i;
    const std::set<Triangle> all(p.triangles.begin(), p.triangles.end());
    double kept_area = 0;
    for (std::size_t t = 0; t < h.triangle_count(); ++t) {
      EXPECT_TRUE(all.contains(h.triangles[t])) << i;
      kept_area += triangle_area(h, t);
    }
    EXPECT_LT(h.triangle_count(), p.triangle_count()) << i;
    const double removed = 1 - kept_area / surface_area(p);
    EXPECT_GT(removed, 4 * 0.0004) << i;
    EXPECT_LT(removed, 4 * 0.0025) << i;
    const std::size_t unused = unused_vertices(h);
    EXPECT_EQ(euler_characteristic(h) - long(unused), 2 - 4) << i;
    EXPECT_EQ(connected_components(h).count, unused + 1) << i;
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    for (const Triangle& t : h.triangles)
      for (int k = 0; k < 3; ++k) ++edges[std::minmax(t[k], t[(k + 1) % 3])];
    std::map<std::uint32_t, int> boundary;
    for (const auto& [e, n] : edges) {
      EXPECT_LE(n, 2) << i;
      if (n == 1) ++boundary[e.first], ++boundary[e.second];
    }
    for (const auto& [v, n] : boundary) EXPECT_EQ(n, 2) << i << " vertex " << v;
    // Noise: the same triangles as with holes only, vertices moved by sigma = 0.1 edge.
    EXPECT_EQ(r.triangles, h.triangles) << i;
    double moved = 0, edge = 0;
    for (std::size_t v = 0; v < p.vertex_count(); ++v) moved += distance(r.positions[v], p.positions[v]);
    for (const Triangle& t : p.triangles) edge += distance(p.positions[t[0]], p.positions[t[1]]);
    moved /= double(p.vertex_count());
    edge /= double(p.triangle_count());
    EXPECT_GT(moved, 0.05 * edge) << i;  // mean |N(0, s^2 I3)| = 1.6 s
    EXPECT_LT(moved, 0.4 * edge) << i;
  }
}

// --pose-scale widens every joint's range: the figures move further from
// their rest shape (distances between vertices change more), on the same meshes.
TEST(Articulated, LargerPoseScaleBendsFurther) {
  ArticulatedOptions o;
  o.poses_per_class = 3;
  o.tessellations = 1;
  o.detail = 0.5;
  const ArticulatedCollection normal = make_articulated_collection(o);
  o.pose_scale = 1.6;
  const ArticulatedCollection large = make_articulated_collection(o);
  auto bend = [](const TriMesh& m, const TriMesh& rest) {  // mean change of sampled vertex distances
    double sum = 0;
    std::size_t pairs = 0;
    const std::size_t n = m.vertex_count(), step = n / 30;
    for (std::size_t a = 0; a < n; a += step)
      for (std::size_t b = a + step; b < n; b += step, ++pairs)
        sum += std::abs(distance(m.positions[a], m.positions[b]) - distance(rest.positions[a], rest.positions[b]));
    return sum / double(pairs) / bounding_box_diagonal(rest);
  };
  double before = 0, after = 0;
  for (std::size_t i = 0; i < normal.shapes.size(); ++i) {
    const TriMesh& rest = normal.rest_meshes[normal.shapes[i].group.index()];
    EXPECT_EQ(large.shapes[i].mesh.triangles, normal.shapes[i].mesh.triangles) << i;
    before += bend(normal.shapes[i].mesh, rest);
    after += bend(large.shapes[i].mesh, rest);
  }
  EXPECT_GT(after, 1.3 * before) << after / before;  // 1.7 on this collection
}

TEST(Articulated, HolesAndNoiseAreTheSameOnOneThread) {
  ArticulatedOptions o;
  o.poses_per_class = 2;
  o.tessellations = 1;
  o.detail = 0.5;
  o.characters = "heavy,cat,centaur,long_hand";
  o.holes = 3;
  o.hole_size = 0.01;
  o.noise = 0.05;
  o.pose_scale = 1.6;
  expect_same_on_one_thread(o);
}

TEST(Articulated, BadOptions) {
  ArticulatedOptions o;
  o.poses_per_class = 0;
  EXPECT_THROW(make_articulated_collection(o), InputError);
  o.poses_per_class = 1;
  o.detail = 0.1;
  EXPECT_THROW(make_articulated_collection(o), InputError);
  o.detail = 1;
  o.tessellations = 5;
  EXPECT_THROW(make_articulated_collection(o), InputError);
  o.tessellations = 1;
  o.holes = 51;
  EXPECT_THROW(make_articulated_collection(o), InputError);
  o.holes = 0;
  o.noise = 0.6;
  EXPECT_THROW(make_articulated_collection(o), InputError);
  o.noise = 0;
  o.hole_size = 0.1;
  EXPECT_THROW(make_articulated_collection(o), InputError);
  o.hole_size = 0.002;
  o.pose_scale = 2.5;
  EXPECT_THROW(make_articulated_collection(o), InputError);
  o.pose_scale = 1;
  for (const char* bad : {"", "cat,cat", "unicorn", "basic,cat", "cat,"}) {
    o.characters = bad;
    EXPECT_THROW(make_articulated_collection(o), InputError) << bad;
  }
}

}  // namespace
}  // namespace topomatch
