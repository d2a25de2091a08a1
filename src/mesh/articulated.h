#pragma once
// An articulated test collection for retrieval that must survive articulation
// (the paper's claim, section 1: the MRG of the integral of geodesic distance
// does not change when a figure bends its joints). Up to 17 characters are built
// from skeletons; each is meshed once per tessellation in a rest pose, and
// every pose is that rest mesh deformed by dual-quaternion skinning, so the
// poses of one character at one tessellation share vertex ids and triangles:
// the ground-truth correspondence is vertex i <-> vertex i. docs/articulated.md.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "common/strong_id.h"
#include "mesh/mesh.h"

namespace topomatch {

/// Shapes with the same group id share vertex count, vertex order and triangle
/// list: vertex i of one is the same material point as vertex i of another.
using ArticulatedGroupId = StrongId<struct ArticulatedGroupTag>;

struct ArticulatedOptions {
  std::uint64_t seed = 1;        ///< same seed, same collection, bit for bit
  unsigned poses_per_class = 8;  ///< 8 characters x 8 poses = 64 shapes by default, in [1, 1000]
  double detail = 1.0;           ///< scales every vertex-count target, in [0.5, 4]
  unsigned tessellations = 3;    ///< rest meshes per character at different resolutions, in [1, 4]
  /// Which characters, one class each: "basic" (the eight of the first
  /// collections), "all" (those and nine that share a topology with one of
  /// them), or a comma-separated list of names (articulated_character_names()).
  std::string characters = "basic";
  /// Small holes punched in every posed shape, in [0, 50]: each removes a
  /// patch of triangles (its vertices stay, unused) of hole_size / 4 to
  /// hole_size of the surface area.
  unsigned holes = 0;
  double hole_size = 0.002;  ///< largest share of the area one hole removes, in [0.0005, 0.05]
  /// Multiplies every joint's limits and swing, in [0.25, 2]; 1 gives the
  /// poses of the first collections bit for bit.
  double pose_scale = 1;
  /// Gaussian noise on every vertex of every posed shape, sigma = noise x the
  /// mean edge length of its rest mesh, in [0, 0.5].
  double noise = 0;
};

struct ArticulatedShape {
  std::string class_name;
  ArticulatedGroupId group;   ///< (character, tessellation); equal groups share vertex ids
  unsigned pose = 0;          ///< index of the pose within its character, 0-based
  unsigned tessellation = 0;  ///< which rest mesh of the character, 0 = coarsest
  TriMesh mesh;
};

/// Every character, in catalogue order: biped, quadruped, octopus, starfish,
/// hand, bird, snake, insect (the "basic" eight), then slender, heavy, child
/// (bipeds), horse, cat, dog, bear (quadrupeds), centaur, long_hand.
std::vector<std::string> articulated_character_names();

struct ArticulatedCollection {
  /// The chosen characters in the order given ("basic" and "all": catalogue order).
  std::vector<std::string> class_names;
  /// Grouped by class in class order, poses_per_class each, pose p using
  /// tessellation p % tessellations. Group ids are class * tessellations + tessellation.
  std::vector<ArticulatedShape> shapes;
  /// The undeformed rest mesh of each group, indexed by group id (size classes x tessellations).
  std::vector<TriMesh> rest_meshes;
};

/// Builds the collection. Each character is a tree of tapered capsules (bones)
/// with its own proportions and limb counts, meshed as the smooth union of the
/// capsules by mesh_implicit (closed, edge-manifold, genus 0, one component);
/// tessellation t is meshed on its own grid (cell = thinnest radius /
/// (1.5 + 0.25 t)) and simplified (simplify_mesh) to about detail x
/// (2,200 / 3,300 / 4,600 / 6,000)[t] vertices, retrying with a larger target or
/// a shifted grid until the result is a closed, oriented, connected genus-0
/// surface (docs/articulated.md). Skinning weights: each vertex is bound to the bone
/// whose skin is nearest, then the weights are diffused over the mesh edges so
/// they blend smoothly across joints; vertices move by dual-quaternion skinning. A pose draws, from its own stream
/// seeded by (seed, class, pose), an angle for every joint within that joint's limits (at most 90 degrees at elbows, 80
/// at knees, 70 at shoulders and finger joints, 10 to 50 at hips and spines), rejects poses in which two bones that
/// share no joint and are apart at rest keep less than half of min(rest gap,
/// half the thicker radius) between their capsules, and finally
/// moves the figure rigidly (uniformly random rotation, translation in
/// [-1, 1]^3). A shape therefore does not depend on poses_per_class, and the
/// result does not depend on the thread count. A character's poses depend on
/// its place in the catalogue, not on which other characters are chosen, so
/// the basic eight are the same, bit for bit, in "basic" and "all". Noise and
/// holes come last, from a stream of each shape's own (they change no pose):
/// holes remove triangles only (vertex ids are kept, a
/// hole's inner vertices stay in the mesh unused), each leaving a disk-shaped
/// hole in one connected surface; then noise moves vertices (docs/articulated.md).
/// Throws InputError if poses_per_class is 0 or > 1000, detail is outside
/// [0.5, 4], tessellations is outside [1, 4], holes > 50, hole_size outside
/// [0.0005, 0.05], pose_scale outside [0.25, 2], noise outside [0, 0.5], or
/// characters names an unknown character or one twice.
ArticulatedCollection make_articulated_collection(const ArticulatedOptions& options = {});

/// Writes shape i (0-based) as `<i+1>.off` in `dir` (created if needed), the
/// Princeton Shape Benchmark class file `classes.cla` exactly as
/// write_synth_collection does, and `correspondence.tsv`: a line
/// "# topomatch articulated correspondence 1", a header line
/// "model\tclass\tgroup\trest_model\tpose\ttessellation\tvertices\ttriangles",
/// then one line per shape: its model id (i+1), class name, group id, the model
/// id of the first shape of its group (whose vertex ids it shares 1:1), pose,
/// tessellation, vertex and triangle counts. Overwrites files of those names.
/// Throws InputError when a file cannot be written.
void write_articulated_collection(const std::filesystem::path& dir, const ArticulatedCollection& collection);

}  // namespace topomatch
