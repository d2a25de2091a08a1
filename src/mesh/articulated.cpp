#include "mesh/articulated.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <numeric>
#include <queue>
#include <sstream>

#include "common/error.h"
#include "common/safe_write.h"
#include "mesh/components.h"
#include "mesh/generate.h"
#include "mesh/io.h"
#include "mesh/modify.h"
#include "mesh/random.h"
#include "mesh/synth.h"

namespace topomatch {

namespace {

using Rng = SplitMix64;

constexpr double kDegree = std::numbers::pi / 180;

Vec3 normalized(const Vec3& v) { return v * (1.0 / norm(v)); }

// ---------------------------------------------------------------- rotations

struct Quat {
  double w = 1, x = 0, y = 0, z = 0;
};

Quat qmul(const Quat& a, const Quat& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
Quat scaled(const Quat& q, double s) { return {q.w * s, q.x * s, q.y * s, q.z * s}; }
Quat added(const Quat& a, const Quat& b) { return {a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z}; }
Quat conjugate(const Quat& q) { return {q.w, -q.x, -q.y, -q.z}; }
double qdot(const Quat& a, const Quat& b) { return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z; }

Quat axis_angle(const Vec3& unit_axis, double angle) {
  const double s = std::sin(angle / 2);
  return {std::cos(angle / 2), unit_axis[0] * s, unit_axis[1] * s, unit_axis[2] * s};
}

Vec3 rotate(const Quat& q, const Vec3& v) {
  Quat r = qmul(qmul(q, Quat{0, v[0], v[1], v[2]}), conjugate(q));
  return {r.x, r.y, r.z};
}

// x -> rotate(q, x) + t
struct Rigid {
  Quat q;
  Vec3 t{0, 0, 0};
};

Vec3 transform_point(const Rigid& g, const Vec3& x) { return rotate(g.q, x) + g.t; }

// ---------------------------------------------------------------- skeletons

// How a joint may bend: positive angles turn the bone towards `toward`
// (about bone x toward), within [lo, hi]; then a swing of at most `swing`
// about a random axis perpendicular to the bone. Angles in degrees.
struct Motion {
  Vec3 toward{0, 0, 0};
  double lo = 0, hi = 0, swing = 0;
};
const Motion k_fixed{};

// Bone b runs from joint `parent` to joint b + 1, its radius tapering from r0 to r1.
struct Bone {
  std::uint32_t parent = 0;
  double r0 = 0, r1 = 0;
  Motion motion;
};

struct Character {
  std::string name;
  std::vector<Vec3> joints{{0, 0, 0}};  // rest positions; joint 0 is the root
  std::vector<Bone> bones;
  double blend = 0.03;  // smooth-union radius between bones

  std::uint32_t add(std::uint32_t from, const Vec3& to, double r0, double r1, const Motion& m) {
    bones.push_back({from, r0, r1, m});
    joints.push_back(to);
    return static_cast<std::uint32_t>(joints.size() - 1);
  }
  Vec3 start(std::size_t b) const { return joints[bones[b].parent]; }
  Vec3 end(std::size_t b) const { return joints[b + 1]; }
  double thickest(std::size_t b) const { return std::max(bones[b].r0, bones[b].r1); }
};

Character named(std::string name, const Vec3& root) {
  Character c;
  c.name = std::move(name);
  c.joints = {root};
  return c;
}

Character biped() {
  Character c = named("biped", {0, 1.0, 0});
  const Vec3 fwd{0, 0, 1}, up{0, 1, 0}, down{0, -1, 0};
  auto spine = c.add(0, {0, 1.28, 0}, 0.15, 0.16, {fwd, -10, 20, 8});
  auto chest = c.add(spine, {0, 1.52, 0}, 0.16, 0.17, {fwd, -5, 15, 6});
  auto neck = c.add(chest, {0, 1.68, 0}, 0.065, 0.065, {fwd, -20, 30, 15});
  c.add(neck, {0, 1.86, 0.01}, 0.105, 0.095, {fwd, -10, 10, 5});
  for (double s : {1.0, -1.0}) {
    auto shoulder = c.add(chest, {0.17 * s, 1.5, 0}, 0.075, 0.07, k_fixed);
    auto elbow = c.add(shoulder, {0.45 * s, 1.5, 0}, 0.062, 0.052, {down, -20, 70, 25});
    auto wrist = c.add(elbow, {0.71 * s, 1.5, 0}, 0.052, 0.045, {fwd, 0, 90, 5});
    c.add(wrist, {0.83 * s, 1.5, 0}, 0.048, 0.042, {down, -30, 30, 10});
    auto hip = c.add(0, {0.12 * s, 0.93, 0}, 0.1, 0.09, k_fixed);
    auto knee = c.add(hip, {0.12 * s, 0.52, 0}, 0.085, 0.065, {fwd, -15, 50, 12});
    auto ankle = c.add(knee, {0.12 * s, 0.1, 0}, 0.062, 0.05, {Vec3{0, 0, -1}, 0, 80, 4});
    c.add(ankle, {0.12 * s, 0.05, 0.15}, 0.05, 0.045, {up, -20, 20, 5});
  }
  return c;
}

Character quadruped() {
  Character c = named("quadruped", {-0.45, 0.62, 0});
  const Vec3 up{0, 1, 0}, fwd{1, 0, 0}, back{-1, 0, 0};
  auto spine = c.add(0, {-0.05, 0.64, 0}, 0.16, 0.17, {up, -10, 10, 8});
  auto chest = c.add(spine, {0.3, 0.66, 0}, 0.17, 0.18, {up, -8, 8, 6});
  auto neck = c.add(chest, {0.5, 0.88, 0}, 0.085, 0.075, {up, -30, 20, 20});
  auto head = c.add(neck, {0.66, 0.92, 0}, 0.1, 0.09, {Vec3{0, -1, 0}, -20, 20, 10});
  c.add(head, {0.82, 0.88, 0}, 0.065, 0.05, k_fixed);
  auto tail = c.add(0, {-0.65, 0.72, 0}, 0.055, 0.048, {up, -30, 30, 25});
  tail = c.add(tail, {-0.85, 0.78, 0}, 0.048, 0.042, {up, -30, 30, 25});
  c.add(tail, {-1.02, 0.8, 0}, 0.042, 0.036, {up, -30, 30, 25});
  for (int front = 0; front < 2; ++front)
    for (double s : {1.0, -1.0}) {
      const double x = front ? 0.3 : -0.45;
      auto shoulder = c.add(front ? chest : 0, {x, 0.55, 0.12 * s}, 0.1, 0.075, k_fixed);
      auto knee = c.add(shoulder, {x, 0.32, 0.12 * s}, 0.07, 0.058, {fwd, -35, 35, 10});
      auto ankle = c.add(knee, {x, 0.08, 0.12 * s}, 0.056, 0.046, {front ? back : fwd, 0, 70, 5});
      c.add(ankle, {x + 0.09, 0.045, 0.12 * s}, 0.046, 0.042, {up, -20, 20, 5});
    }
  return c;
}

// k arms radiating in the xz plane from the root: a fixed bone to `start`, then
// one movable bone of length `step` per further radius (radii.size() - 2 of them).
void radial_arms(Character& c, unsigned k, double start, double droop, const std::vector<double>& radii, double step,
                 const Motion& curl) {
  for (unsigned i = 0; i < k; ++i) {
    const double a = 2 * std::numbers::pi * (i + 0.5) / k;
    const Vec3 d{std::cos(a), 0, std::sin(a)};
    const Vec3 origin = c.joints[0];
    std::uint32_t j = c.add(0, origin + d * start + Vec3{0, -droop, 0}, radii[0], radii[1], k_fixed);
    for (std::size_t s = 1; s + 1 < radii.size(); ++s) {
      const Vec3 to = c.joints[j] + d * step + Vec3{0, -droop * 0.3, 0};
      j = c.add(j, to, radii[s], radii[s + 1], curl);
    }
  }
}

Character octopus() {
  Character c = named("octopus", {0, 0.45, 0});
  c.add(0, {0, 0.95, -0.06}, 0.26, 0.24, {Vec3{0, 0, 1}, -10, 10, 5});
  radial_arms(c, 8, 0.3, 0.1, {0.11, 0.085, 0.072, 0.062, 0.052, 0.044}, 0.2, {Vec3{0, -1, 0}, -35, 45, 20});
  return c;
}

Character starfish() {
  Character c = named("starfish", {0, 0, 0});
  radial_arms(c, 5, 0.2, 0, {0.17, 0.135, 0.11, 0.085, 0.065, 0.048}, 0.2, {Vec3{0, 1, 0}, -30, 30, 8});
  return c;
}

Character hand() {
  Character c = named("hand", {0, 0, 0});
  const Vec3 palm{0, 0, 1};
  c.add(0, {0, -0.35, 0}, 0.08, 0.085, k_fixed);
  const double knuckle_x[4] = {-0.19, -0.065, 0.065, 0.19}, knuckle_y[4] = {0.47, 0.51, 0.5, 0.44};
  const double spread[4] = {-9, -3, 3, 9}, length[4] = {0.19, 0.23, 0.21, 0.17};
  for (int f = 0; f < 4; ++f) {
    std::uint32_t j = c.add(0, {knuckle_x[f], knuckle_y[f], 0}, 0.075, 0.062, k_fixed);
    const Vec3 d{std::sin(spread[f] * kDegree), std::cos(spread[f] * kDegree), 0};
    const double r[4] = {0.05, 0.044, 0.04, 0.036}, part[3] = {1.0, 0.62, 0.48};
    for (int p = 0; p < 3; ++p)
      j = c.add(j, c.joints[j] + d * (length[f] * part[p]), r[p], r[p + 1],
                {palm, p == 0 ? -10.0 : 0.0, 70, p == 0 ? 6.0 : 2.0});
  }
  std::uint32_t j = c.add(0, {0.22, 0.17, 0.04}, 0.075, 0.058, k_fixed);
  const Vec3 d = normalized({0.7, 0.7, 0.1});
  const double r[4] = {0.054, 0.047, 0.042, 0.037}, len[3] = {0.15, 0.11, 0.09};
  for (int p = 0; p < 3; ++p) j = c.add(j, c.joints[j] + d * len[p], r[p], r[p + 1], {palm, 0, 50, 4});
  c.blend = 0.035;
  return c;
}

Character bird() {
  Character c = named("bird", {-0.1, 0.55, 0});
  const Vec3 up{0, 1, 0}, fwd{1, 0, 0}, back{-1, 0, 0};
  auto chest = c.add(0, {0.25, 0.6, 0}, 0.17, 0.16, {up, -10, 10, 5});
  auto neck = c.add(chest, {0.42, 0.8, 0}, 0.065, 0.058, {fwd, -25, 25, 20});
  auto head = c.add(neck, {0.5, 0.86, 0}, 0.09, 0.085, {Vec3{0, -1, 0}, -15, 15, 8});
  c.add(head, {0.66, 0.83, 0}, 0.05, 0.036, k_fixed);
  c.add(0, {-0.42, 0.62, 0}, 0.08, 0.05, {up, -20, 20, 10});
  for (double s : {1.0, -1.0}) {
    auto shoulder = c.add(chest, {0.2, 0.66, 0.14 * s}, 0.075, 0.065, k_fixed);
    auto elbow = c.add(shoulder, {0.18, 0.68, 0.44 * s}, 0.058, 0.048, {up, -30, 50, 15});
    auto wrist = c.add(elbow, {0.13, 0.68, 0.74 * s}, 0.048, 0.042, {back, 0, 60, 5});
    c.add(wrist, {0.06, 0.68, 0.98 * s}, 0.042, 0.036, {back, 0, 50, 5});
    auto hip = c.add(0, {0.0, 0.45, 0.08 * s}, 0.075, 0.06, k_fixed);
    auto knee = c.add(hip, {0.05, 0.25, 0.08 * s}, 0.048, 0.042, {fwd, -30, 30, 10});
    auto ankle = c.add(knee, {0.02, 0.06, 0.08 * s}, 0.042, 0.038, {back, 0, 60, 5});
    c.add(ankle, {0.13, 0.04, 0.08 * s}, 0.038, 0.036, {up, -20, 20, 5});
  }
  return c;
}

Character snake() {
  Character c = named("snake", {0, 0.1, 0});
  const double r[12] = {0.035, 0.05, 0.062, 0.07, 0.075, 0.078, 0.078, 0.076, 0.074, 0.07, 0.095, 0.07};
  std::uint32_t j = 0;
  for (int s = 0; s < 11; ++s) j = c.add(j, {0.22 * (s + 1), 0.1, 0}, r[s], r[s + 1], {Vec3{0, 0, 1}, -35, 35, 10});
  return c;
}

Character insect() {
  Character c = named("insect", {-0.55, 0.3, 0});
  const Vec3 up{0, 1, 0}, fwd{1, 0, 0};
  auto abdomen = c.add(0, {-0.25, 0.32, 0}, 0.1, 0.15, {up, -15, 15, 10});
  auto thorax = c.add(abdomen, {0.14, 0.34, 0}, 0.09, 0.09, {up, -10, 10, 5});
  auto head = c.add(thorax, {0.28, 0.36, 0}, 0.095, 0.08, {up, -20, 20, 15});
  for (double s : {1.0, -1.0}) {
    auto a = c.add(head, {0.38, 0.5, 0.06 * s}, 0.04, 0.036, {up, -20, 20, 20});
    c.add(a, {0.5, 0.56, 0.15 * s}, 0.036, 0.032, {up, -20, 20, 20});
    const double x[3] = {0.22, 0.06, -0.1}, fan[3] = {0.14, 0.0, -0.14};
    for (int l = 0; l < 3; ++l) {
      auto coxa = c.add(thorax, {x[l], 0.3, 0.1 * s}, 0.06, 0.05, k_fixed);
      auto knee = c.add(coxa, {x[l] + fan[l], 0.45, 0.3 * s}, 0.045, 0.04, {fwd, -25, 25, 10});
      c.add(knee, {x[l] + 1.5 * fan[l], 0.0, 0.45 * s}, 0.04, 0.034, {Vec3{0, 0, s}, -20, 30, 5});
    }
  }
  return c;
}

// ------------------------------------------------- characters sharing a topology
//
// The characters below (characters "all") share a skeleton topology with one
// of the eight above and differ from it in proportions and thickness only, as
// the figures of one topology in a real collection do (several humans, several
// four-legged animals). Lengths and radii are in the units of the eight above.

// A biped of the biped's topology: pelvis, two spine bones, neck, head; per side
// a fixed clavicle, upper arm, forearm, hand; a fixed hip, thigh, shin, foot.
struct BipedBuild {
  double leg = 0.83;       // hip to ankle
  double torso = 0.52;     // pelvis to the top of the chest
  double arm = 0.54;       // shoulder to wrist
  double shoulder = 0.17;  // half the shoulder width
  double hip = 0.12;       // half the hip width
  double body_r = 0.16;    // torso radius
  double limb_r = 0.09;    // thigh radius at the hip
  double arm_r = 0.062;    // upper-arm radius at the shoulder
  double head_r = 0.1;     // head radius
  double neck = 0.16;      // chest to the base of the head
};

Character biped_like(std::string name, const BipedBuild& p) {
  const double ankle_y = 0.1, hip_y = ankle_y + p.leg, root_y = hip_y + 0.07;
  Character c = named(std::move(name), {0, root_y, 0});
  const Vec3 fwd{0, 0, 1}, up{0, 1, 0}, down{0, -1, 0};
  const double chest_y = root_y + p.torso;
  auto spine = c.add(0, {0, root_y + 0.55 * p.torso, 0}, 0.94 * p.body_r, p.body_r, {fwd, -10, 20, 8});
  auto chest = c.add(spine, {0, chest_y, 0}, p.body_r, 1.06 * p.body_r, {fwd, -5, 15, 6});
  auto neck = c.add(chest, {0, chest_y + p.neck, 0}, 0.4 * p.body_r, 0.4 * p.body_r, {fwd, -20, 30, 15});
  c.add(neck, {0, chest_y + p.neck + 1.5 * p.head_r, 0.01}, p.head_r, 0.92 * p.head_r, {fwd, -10, 10, 5});
  const double arm_y = chest_y - 0.02, hand = 0.22 * p.arm, foot = 1.6 * p.limb_r + 0.01;
  for (double s : {1.0, -1.0}) {
    auto clavicle = c.add(chest, {p.shoulder * s, arm_y, 0}, 1.2 * p.arm_r, 1.13 * p.arm_r, k_fixed);
    auto elbow =
        c.add(clavicle, {(p.shoulder + 0.52 * p.arm) * s, arm_y, 0}, p.arm_r, 0.84 * p.arm_r, {down, -20, 70, 25});
    auto wrist = c.add(elbow, {(p.shoulder + p.arm) * s, arm_y, 0}, 0.84 * p.arm_r, 0.73 * p.arm_r, {fwd, 0, 90, 5});
    c.add(wrist, {(p.shoulder + p.arm + hand) * s, arm_y, 0}, 0.77 * p.arm_r, 0.68 * p.arm_r, {down, -30, 30, 10});
    auto hip = c.add(0, {p.hip * s, hip_y, 0}, 1.1 * p.limb_r, p.limb_r, k_fixed);
    auto knee = c.add(hip, {p.hip * s, hip_y - 0.5 * p.leg, 0}, 0.94 * p.limb_r, 0.72 * p.limb_r, {fwd, -15, 50, 12});
    auto ankle = c.add(knee, {p.hip * s, ankle_y, 0}, 0.69 * p.limb_r, 0.56 * p.limb_r, {Vec3{0, 0, -1}, 0, 80, 4});
    c.add(ankle, {p.hip * s, 0.05, foot}, 0.56 * p.limb_r, 0.5 * p.limb_r, {up, -20, 20, 5});
  }
  return c;
}

// A tall slender adult: long legs and arms, narrow shoulders, thin limbs.
Character slender() {
  return biped_like("slender", {.leg = 1.0,
                                .torso = 0.56,
                                .arm = 0.64,
                                .shoulder = 0.15,
                                .hip = 0.1,
                                .body_r = 0.12,
                                .limb_r = 0.068,
                                .arm_r = 0.048,
                                .head_r = 0.09,
                                .neck = 0.17});
}

// A heavy figure with short legs: wide thick torso, thick short limbs.
Character heavy() {
  return biped_like("heavy", {.leg = 0.58,
                              .torso = 0.58,
                              .arm = 0.5,
                              .shoulder = 0.27,
                              .hip = 0.16,
                              .body_r = 0.23,
                              .limb_r = 0.12,
                              .arm_r = 0.082,
                              .head_r = 0.11,
                              .neck = 0.13});
}

// Child proportions: a large head, a short torso and short limbs.
Character child() {
  return biped_like("child", {.leg = 0.52,
                              .torso = 0.42,
                              .arm = 0.4,
                              .shoulder = 0.15,
                              .hip = 0.1,
                              .body_r = 0.14,
                              .limb_r = 0.075,
                              .arm_r = 0.052,
                              .head_r = 0.15,
                              .neck = 0.11});
}

// A quadruped of the quadruped's topology: horizontal body (two bones), neck,
// head, snout, tail; four legs of 3 bones on fixed shoulders and hips. The
// tail has `tail_bones` bones (1 to 4), which changes no branching.
struct QuadrupedBuild {
  double body = 0.75;       // hip to shoulder along x
  double leg = 0.5;         // shoulder to ankle
  double body_r = 0.17;     // body radius
  double leg_r = 0.07;      // thigh radius below the fixed shoulder bone
  double neck = 0.3;        // chest to head
  double neck_rise = 0.73;  // sine of the neck's rise above the horizontal
  double head_r = 0.1;      // head radius
  double snout = 0.16;      // head to the tip of the snout
  double tail = 0.2;        // length of one tail bone
  double tail_r = 0.055;    // tail radius at its root
  double tail_rise = 0.3;   // slope of the tail (negative: it hangs)
  unsigned tail_bones = 3;
};

Character quadruped_like(std::string name, const QuadrupedBuild& p) {
  const double body_y = p.leg + 0.12, hind_x = -p.body / 2, fore_x = p.body / 2;
  Character c = named(std::move(name), {hind_x, body_y, 0});
  const Vec3 up{0, 1, 0}, fwd{1, 0, 0}, back{-1, 0, 0};
  auto spine = c.add(0, {hind_x + 0.53 * p.body, body_y + 0.02, 0}, 0.94 * p.body_r, p.body_r, {up, -10, 10, 8});
  auto chest = c.add(spine, {fore_x, body_y + 0.04, 0}, p.body_r, 1.06 * p.body_r, {up, -8, 8, 6});
  const double run = std::sqrt(1 - p.neck_rise * p.neck_rise);
  const Vec3 head_at = c.joints[chest] + Vec3{run, p.neck_rise, 0} * p.neck;
  auto neck = c.add(chest, head_at, 0.5 * p.body_r, 0.44 * p.body_r, {up, -30, 20, 20});
  auto head = c.add(neck, head_at + Vec3{0.16 * p.head_r / 0.1, 0.04, 0}, p.head_r, 0.9 * p.head_r,
                    {Vec3{0, -1, 0}, -20, 20, 10});
  c.add(head, c.joints[head] + Vec3{p.snout, -0.04, 0}, 0.65 * p.head_r, 0.5 * p.head_r, k_fixed);
  std::uint32_t tail = 0;
  const Vec3 tail_step = normalized(Vec3{-1, p.tail_rise, 0}) * p.tail;
  for (unsigned k = 0; k < p.tail_bones; ++k) {
    const double r0 = p.tail_r * (1 - 0.1 * k), r1 = p.tail_r * (1 - 0.1 * (k + 1));
    tail = c.add(tail, c.joints[tail] + tail_step, r0, r1, {up, -30, 30, 25});
  }
  const double side = 0.7 * p.body_r;
  for (int front = 0; front < 2; ++front)
    for (double s : {1.0, -1.0}) {
      const double x = front ? fore_x : hind_x, knee_y = 0.08 + 0.48 * p.leg;
      auto shoulder = c.add(front ? chest : 0, {x, body_y - 0.07, side * s}, 1.4 * p.leg_r, p.leg_r, k_fixed);
      auto knee = c.add(shoulder, {x, knee_y, side * s}, p.leg_r, 0.83 * p.leg_r, {fwd, -35, 35, 10});
      auto ankle = c.add(knee, {x, 0.08, side * s}, 0.8 * p.leg_r, 0.66 * p.leg_r, {front ? back : fwd, 0, 70, 5});
      c.add(ankle, {x + 1.3 * p.leg_r, 0.045, side * s}, 0.66 * p.leg_r, 0.6 * p.leg_r, {up, -20, 20, 5});
    }
  return c;
}

// Long legs, a long raised neck, a long head; a short hanging tail.
Character horse() {
  return quadruped_like("horse", {.body = 0.85,
                                  .leg = 0.78,
                                  .body_r = 0.19,
                                  .leg_r = 0.062,
                                  .neck = 0.45,
                                  .neck_rise = 0.8,
                                  .head_r = 0.085,
                                  .snout = 0.26,
                                  .tail = 0.22,
                                  .tail_r = 0.05,
                                  .tail_rise = -1.2,
                                  .tail_bones = 2});
}

// Short legs, a slim body and a long thin tail of four bones.
Character cat() {
  return quadruped_like("cat", {.body = 0.7,
                                .leg = 0.32,
                                .body_r = 0.12,
                                .leg_r = 0.045,
                                .neck = 0.16,
                                .neck_rise = 0.7,
                                .head_r = 0.095,
                                .snout = 0.06,
                                .tail = 0.2,
                                .tail_r = 0.036,
                                .tail_rise = 0.4,
                                .tail_bones = 4});
}

// Medium legs, a medium snout and a tail of three bones.
Character dog() {
  return quadruped_like("dog", {.body = 0.72,
                                .leg = 0.46,
                                .body_r = 0.14,
                                .leg_r = 0.055,
                                .neck = 0.24,
                                .neck_rise = 0.6,
                                .head_r = 0.09,
                                .snout = 0.14,
                                .tail = 0.15,
                                .tail_r = 0.042,
                                .tail_rise = 0.8,
                                .tail_bones = 3});
}

// Heavy and thick: a wide body, short thick legs, a big head, a stub of a tail.
Character bear() {
  return quadruped_like("bear", {.body = 0.8,
                                 .leg = 0.36,
                                 .body_r = 0.27,
                                 .leg_r = 0.1,
                                 .neck = 0.18,
                                 .neck_rise = 0.3,
                                 .head_r = 0.14,
                                 .snout = 0.1,
                                 .tail = 0.08,
                                 .tail_r = 0.06,
                                 .tail_rise = 0.2,
                                 .tail_bones = 1});
}

// A horse-like body whose front carries a human torso (two spine bones, neck,
// head, arms of 3 bones on fixed clavicles) instead of a neck and head.
Character centaur() {
  const QuadrupedBuild p{.body = 0.8, .leg = 0.7, .body_r = 0.18, .leg_r = 0.058};
  const double body_y = p.leg + 0.12, hind_x = -p.body / 2, fore_x = p.body / 2;
  Character c = named("centaur", {hind_x, body_y, 0});
  const Vec3 up{0, 1, 0}, fwd{1, 0, 0}, back{-1, 0, 0}, down{0, -1, 0};
  auto spine = c.add(0, {hind_x + 0.53 * p.body, body_y + 0.02, 0}, 0.94 * p.body_r, p.body_r, {up, -10, 10, 8});
  auto withers = c.add(spine, {fore_x, body_y + 0.04, 0}, p.body_r, 1.04 * p.body_r, {up, -8, 8, 6});
  auto waist = c.add(withers, {fore_x + 0.06, body_y + 0.34, 0}, 0.14, 0.13, {fwd, -10, 25, 8});
  auto chest = c.add(waist, {fore_x + 0.07, body_y + 0.62, 0}, 0.13, 0.15, {fwd, -5, 15, 6});
  auto neck = c.add(chest, {fore_x + 0.08, body_y + 0.78, 0}, 0.06, 0.06, {fwd, -20, 30, 15});
  c.add(neck, {fore_x + 0.09, body_y + 0.96, 0}, 0.1, 0.09, {fwd, -10, 10, 5});
  auto tail = c.add(0, {hind_x - 0.12, body_y - 0.12, 0}, 0.05, 0.044, {up, -30, 30, 25});
  c.add(tail, {hind_x - 0.22, body_y - 0.32, 0}, 0.044, 0.038, {up, -30, 30, 25});
  const Vec3 side{0, 0, 1};
  for (double s : {1.0, -1.0}) {
    const Vec3 at{fore_x + 0.07, body_y + 0.6, 0};
    auto clavicle = c.add(chest, at + side * (0.17 * s), 0.07, 0.065, k_fixed);
    auto elbow = c.add(clavicle, at + side * (0.44 * s), 0.058, 0.05, {down, -20, 70, 25});
    auto wrist = c.add(elbow, at + side * (0.69 * s), 0.05, 0.043, {fwd, 0, 90, 5});
    c.add(wrist, at + side * (0.81 * s), 0.046, 0.04, {down, -30, 30, 10});
  }
  const double half = 0.7 * p.body_r;
  for (int front = 0; front < 2; ++front)
    for (double s : {1.0, -1.0}) {
      const double x = front ? fore_x : hind_x, knee_y = 0.08 + 0.48 * p.leg;
      auto shoulder = c.add(front ? withers : 0, {x, body_y - 0.07, half * s}, 1.4 * p.leg_r, p.leg_r, k_fixed);
      auto knee = c.add(shoulder, {x, knee_y, half * s}, p.leg_r, 0.83 * p.leg_r, {fwd, -35, 35, 10});
      auto ankle = c.add(knee, {x, 0.08, half * s}, 0.8 * p.leg_r, 0.66 * p.leg_r, {front ? back : fwd, 0, 70, 5});
      c.add(ankle, {x + 1.3 * p.leg_r, 0.045, half * s}, 0.66 * p.leg_r, 0.6 * p.leg_r, {up, -20, 20, 5});
    }
  return c;
}

// A second hand of the hand's topology: a narrow palm, long thin fingers and a
// long thumb (a pianist's hand next to the broad one above).
Character long_hand() {
  Character c = named("long_hand", {0, 0, 0});
  const Vec3 palm{0, 0, 1};
  c.add(0, {0, -0.32, 0}, 0.065, 0.07, k_fixed);
  const double knuckle_x[4] = {-0.15, -0.05, 0.05, 0.15}, knuckle_y[4] = {0.47, 0.51, 0.5, 0.45};
  const double spread[4] = {-8, -3, 3, 8}, length[4] = {0.27, 0.32, 0.3, 0.24};
  for (int f = 0; f < 4; ++f) {
    std::uint32_t j = c.add(0, {knuckle_x[f], knuckle_y[f], 0}, 0.06, 0.046, k_fixed);
    const Vec3 d{std::sin(spread[f] * kDegree), std::cos(spread[f] * kDegree), 0};
    const double r[4] = {0.038, 0.034, 0.031, 0.028}, part[3] = {1.0, 0.62, 0.48};
    for (int p = 0; p < 3; ++p)
      j = c.add(j, c.joints[j] + d * (length[f] * part[p]), r[p], r[p + 1],
                {palm, p == 0 ? -10.0 : 0.0, 70, p == 0 ? 6.0 : 2.0});
  }
  std::uint32_t j = c.add(0, {0.17, 0.15, 0.04}, 0.06, 0.046, k_fixed);
  const Vec3 d = normalized({0.7, 0.7, 0.1});
  const double r[4] = {0.042, 0.037, 0.033, 0.029}, len[3] = {0.2, 0.15, 0.12};
  for (int p = 0; p < 3; ++p) j = c.add(j, c.joints[j] + d * len[p], r[p], r[p + 1], {palm, 0, 50, 4});
  c.blend = 0.03;
  return c;
}

// The catalogue, in order: the eight basic characters, then those that share a topology with one of them.
constexpr std::size_t kBasicCharacters = 8;
const std::vector<std::string>& catalogue() {
  static const std::vector<std::string> names = {"biped", "quadruped", "octopus", "starfish", "hand",     "bird",
                                                 "snake", "insect",    "slender", "heavy",    "child",    "horse",
                                                 "cat",   "dog",       "bear",    "centaur",  "long_hand"};
  return names;
}

Character character(std::size_t index) {
  using Builder = Character (*)();
  static constexpr Builder builders[] = {biped, quadruped, octopus, starfish, hand, bird, snake,   insect,   slender,
                                         heavy, child,     horse,   cat,      dog,  bear, centaur, long_hand};
  static_assert(std::size(builders) == 17);
  return builders[index]();
}

// Catalogue indices of a --characters value: "basic", "all" or a comma-separated list of names.
std::vector<std::size_t> selected_characters(const std::string& spec) {
  const std::vector<std::string>& names = catalogue();
  std::vector<std::size_t> out;
  if (spec == "basic" || spec == "all") {
    for (std::size_t i = 0; i < (spec == "all" ? names.size() : kBasicCharacters); ++i) out.push_back(i);
    return out;
  }
  std::stringstream in(spec + ",");  // so that a trailing comma leaves an empty name
  for (std::string name; std::getline(in, name, ',');) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end())
      throw InputError("synth --articulated: unknown character '" + name + "' (basic, all, or names from " +
                       names.front() + " ... " + names.back() + ")");
    const auto index = static_cast<std::size_t>(it - names.begin());
    if (std::find(out.begin(), out.end(), index) != out.end())
      throw InputError("synth --articulated: character '" + name + "' given twice");
    out.push_back(index);
  }
  if (out.empty()) throw InputError("synth --articulated: no characters selected");
  return out;
}

// ---------------------------------------------------------------- geometry

double smooth_min(double a, double b, double k) {
  double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

// Signed distance-like value to the tapered capsule of bone b (exact for r0 == r1).
double bone_distance(const Character& c, std::size_t b, const Vec3& p) {
  const Vec3 a = c.start(b), ab = c.end(b) - a;
  const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
  return distance(p, a + ab * t) - (c.bones[b].r0 + (c.bones[b].r1 - c.bones[b].r0) * t);
}

// Distance between segments [p1, q1] and [p2, q2] (Ericson, Real-Time Collision Detection 5.1.9).
double segment_segment_distance(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2) {
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = dot(d1, d1), e = dot(d2, d2), f = dot(d2, r), cc = dot(d1, r), b = dot(d1, d2);
  const double denom = a * e - b * b;
  double s = denom > 1e-14 ? std::clamp((b * f - cc * e) / denom, 0.0, 1.0) : 0.0;
  double t = (b * s + f) / e;
  if (t < 0) {
    t = 0;
    s = std::clamp(-cc / a, 0.0, 1.0);
  } else if (t > 1) {
    t = 1;
    s = std::clamp((b - cc) / a, 0.0, 1.0);
  }
  return distance(p1 + d1 * s, p2 + d2 * t);
}

TriMesh mesh_character(const Character& c, double cell) {
  auto f = [&](const Vec3& p) {
    double d = bone_distance(c, 0, p);
    for (std::size_t b = 1; b < c.bones.size(); ++b) d = smooth_min(d, bone_distance(c, b, p), c.blend);
    return d;
  };
  Vec3 lo = c.joints[0], hi = c.joints[0];
  double reach = 0;
  for (std::size_t b = 0; b < c.bones.size(); ++b) reach = std::max(reach, c.thickest(b));
  for (const Vec3& j : c.joints)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], j[k]), hi[k] = std::max(hi[k], j[k]);
  const double margin = reach + c.blend + 2 * cell;
  return mesh_implicit(f, lo - Vec3{margin, margin, margin}, hi + Vec3{margin, margin, margin}, cell,
                       kImplicitRelaxIterations);
}

// A closed, consistently oriented, connected surface of genus 0: every
// directed edge once, its reverse once, V - E + F = 2, one component.
bool is_oriented_sphere(const TriMesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (++directed[{t[k], t[(k + 1) % 3]}] > 1) return false;
  for (const auto& [e, count] : directed)
    if (!directed.contains({e.second, e.first})) return false;
  const long euler = static_cast<long>(mesh.vertex_count()) - static_cast<long>(directed.size() / 2) +
                     static_cast<long>(mesh.triangle_count());
  return euler == 2 && connected_components(mesh).count == 1;
}

// Tessellation `level` of a character: the implicit surface on a grid of
// cell thinnest radius / (1.5 + 0.25 level) (fine enough for the thinnest
// bone; each level has its own grid), then simplified by meshoptimizer to
// about `target` vertices; the fine mesh itself if every try breaks the surface.
TriMesh mesh_with_target(const Character& c, double target, std::size_t level) {
  double thinnest = c.thickest(0);
  for (const Bone& b : c.bones) thinnest = std::min({thinnest, b.r0, b.r1});
  const double cell = thinnest / (1.5 + 0.25 * static_cast<double>(level));
  // The simplifier occasionally pinches a thin part; a slightly larger target
  // or a slightly different grid avoids it.
  for (double grid : {1.0, 0.96, 0.92}) {
    TriMesh fine = mesh_character(c, cell * grid);
    if (static_cast<double>(fine.vertex_count()) <= 1.2 * target) return fine;
    for (double more : {1.0, 1.1, 1.25, 1.5}) {
      TriMesh coarse = simplify_mesh(fine, more * target / static_cast<double>(fine.vertex_count()));
      if (is_oriented_sphere(coarse)) return coarse;
    }
  }
  return mesh_character(c, cell);
}

// ---------------------------------------------------------------- skinning

// Per vertex, bone weights (row-major, vertex_count x bones, rows sum to 1):
// each vertex is bound to the bone whose skin is nearest, then the weights are
// averaged over mesh neighbours (Jacobi steps), so they blend across joints
// over a band a few edges wide whatever the tessellation.
std::vector<double> skin_weights(const Character& c, const TriMesh& mesh, double band) {
  const std::size_t n = mesh.vertex_count(), nb = c.bones.size();
  std::vector<double> w(n * nb, 0.0);
  for (std::size_t v = 0; v < n; ++v) {
    std::size_t best = 0;
    double best_d = bone_distance(c, 0, mesh.positions[v]);
    for (std::size_t b = 1; b < nb; ++b) {
      double d = bone_distance(c, b, mesh.positions[v]);
      if (d < best_d) best = b, best_d = d;
    }
    w[v * nb + best] = 1;
  }
  std::vector<std::vector<std::uint32_t>> neighbours(n);
  double edge_sum = 0;
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      neighbours[t[k]].push_back(t[(k + 1) % 3]);
      edge_sum += distance(mesh.positions[t[k]], mesh.positions[t[(k + 1) % 3]]);
    }
  const double edge = edge_sum / (3.0 * static_cast<double>(mesh.triangle_count()));
  // Each Jacobi step spreads the weights by about half an edge (std dev), so
  // (band / edge)^2 * 4 steps give a blend band of about `band`.
  const unsigned steps = std::clamp(static_cast<unsigned>(std::lround(4 * (band / edge) * (band / edge))), 2u, 200u);
  std::vector<double> next(w.size());
  for (unsigned it = 0; it < steps; ++it) {
    for (std::size_t v = 0; v < n; ++v) {
      const double share = 1.0 / static_cast<double>(neighbours[v].size() + 1);
      for (std::size_t b = 0; b < nb; ++b) {
        double s = w[v * nb + b];
        for (std::uint32_t u : neighbours[v]) s += w[u * nb + b];
        next[v * nb + b] = s * share;
      }
    }
    std::swap(w, next);
  }
  return w;
}

// Dual-quaternion skinning (Kavan et al. 2007): blend the unit dual
// quaternions of the bones, each sign-aligned with the heaviest one.
TriMesh skin(const TriMesh& rest, const std::vector<double>& weights, const std::vector<Rigid>& bones) {
  const std::size_t nb = bones.size();
  std::vector<Quat> dual(nb);
  for (std::size_t b = 0; b < nb; ++b)
    dual[b] = scaled(qmul(Quat{0, bones[b].t[0], bones[b].t[1], bones[b].t[2]}, bones[b].q), 0.5);
  TriMesh out = rest;
  for (std::size_t v = 0; v < rest.vertex_count(); ++v) {
    const double* w = &weights[v * nb];
    const std::size_t heaviest = static_cast<std::size_t>(std::max_element(w, w + nb) - w);
    Quat real{0, 0, 0, 0}, du{0, 0, 0, 0};
    for (std::size_t b = 0; b < nb; ++b) {
      if (w[b] == 0) continue;
      const double s = qdot(bones[b].q, bones[heaviest].q) < 0 ? -w[b] : w[b];
      real = added(real, scaled(bones[b].q, s));
      du = added(du, scaled(dual[b], s));
    }
    const double len = std::sqrt(qdot(real, real));
    real = scaled(real, 1 / len);
    du = scaled(du, 1 / len);
    const Quat t = scaled(qmul(du, conjugate(real)), 2);
    out.positions[v] = rotate(real, rest.positions[v]) + Vec3{t.x, t.y, t.z};
  }
  return out;
}

// ---------------------------------------------------------------- poses

// Bone transforms (rest -> posed) for one joint-angle draw, scaled by `amount`.
std::vector<Rigid> forward_kinematics(const Character& c, const std::vector<double>& draws, double amount) {
  std::vector<Rigid> joint(c.joints.size());  // transform of the bone ending at each joint; root = identity
  std::vector<Rigid> bone(c.bones.size());
  for (std::size_t b = 0; b < c.bones.size(); ++b) {
    const Motion& m = c.bones[b].motion;
    const Vec3 p = c.start(b), d = normalized(c.end(b) - p);
    Quat local;
    if (m.hi > m.lo || m.swing > 0) {
      const double bend = (m.lo + (m.hi - m.lo) * draws[3 * b]) * kDegree * amount;
      const Vec3 ref = std::abs(d[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
      const Vec3 e1 = normalized(cross(d, ref)), e2 = cross(d, e1);
      const double phi = 2 * std::numbers::pi * draws[3 * b + 1];
      const Quat swing =
          axis_angle(e1 * std::cos(phi) + e2 * std::sin(phi), m.swing * kDegree * draws[3 * b + 2] * amount);
      local = norm(m.toward) > 0 ? qmul(axis_angle(normalized(cross(d, m.toward)), bend), swing) : swing;
    }
    const Rigid& parent = joint[c.bones[b].parent];
    bone[b].q = qmul(parent.q, local);
    bone[b].t = rotate(parent.q, p - rotate(local, p)) + parent.t;
    joint[b + 1] = bone[b];
  }
  return bone;
}

bool share_joint(const Character& c, std::size_t a, std::size_t b) {
  return c.bones[a].parent == c.bones[b].parent || c.bones[a].parent == b + 1 || c.bones[b].parent == a + 1;
}

// Gap between the skins of bones a and b (their thickest radii) under transforms g.
double gap(const Character& c, const std::vector<Rigid>& g, std::size_t a, std::size_t b) {
  return segment_segment_distance(transform_point(g[a], c.start(a)), transform_point(g[a], c.end(a)),
                                  transform_point(g[b], c.start(b)), transform_point(g[b], c.end(b))) -
         c.thickest(a) - c.thickest(b);
}

// Two bones that share no joint and are apart at rest keep at least half of
// their rest gap, or of the thicker radius if that is smaller, between their
// skins. (Bones already merged at rest, such as neighbouring arm roots, are
// joined by skin anyway.)
bool clear(const Character& c, const std::vector<Rigid>& posed) {
  const std::vector<Rigid> rest(c.bones.size());
  for (std::size_t a = 0; a < c.bones.size(); ++a)
    for (std::size_t b = a + 1; b < c.bones.size(); ++b) {
      if (share_joint(c, a, b)) continue;
      const double at_rest = gap(c, rest, a, b);
      if (at_rest <= 0) continue;
      if (gap(c, posed, a, b) < 0.5 * std::min(at_rest, 0.5 * std::max(c.thickest(a), c.thickest(b)))) return false;
    }
  return true;
}

// Joint angles drawn until the pose is clear; after every failed draw the
// angles are scaled down a little, so the rest pose (always clear) ends the search.
// `scale` multiplies every joint's limits and swing.
std::vector<Rigid> random_pose(const Character& c, double scale, Rng& rng) {
  constexpr int kTries = 40;
  std::vector<double> draws(3 * c.bones.size());
  for (int attempt = 0; attempt < kTries; ++attempt) {
    for (double& d : draws) d = rng.uniform(0, 1);
    std::vector<Rigid> posed = forward_kinematics(c, draws, scale * (1.0 - static_cast<double>(attempt) / kTries));
    if (clear(c, posed)) return posed;
  }
  return std::vector<Rigid>(c.bones.size());
}

// A uniformly random rotation (Shoemake) about the rest centroid, then a translation in [-1, 1]^3.
Rigid random_placement(const TriMesh& rest, Rng& rng) {
  const double u1 = rng.uniform(0, 1), u2 = rng.uniform(0, 2 * std::numbers::pi),
               u3 = rng.uniform(0, 2 * std::numbers::pi);
  Rigid g;
  g.q = {std::sqrt(1 - u1) * std::sin(u2), std::sqrt(1 - u1) * std::cos(u2), std::sqrt(u1) * std::sin(u3),
         std::sqrt(u1) * std::cos(u3)};
  Vec3 centre{0, 0, 0};
  for (const Vec3& p : rest.positions) centre = centre + p;
  centre = centre * (1.0 / static_cast<double>(rest.vertex_count()));
  const Vec3 offset{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
  g.t = offset - rotate(g.q, centre);
  return g;
}

// ---------------------------------------------------------------- holes

// The surface with `removed` triangles taken out is still one connected piece
// whose boundary is `holes` disjoint simple loops, each around a removed disk:
// at most two boundary edges meet at a vertex, the surface (its used vertices)
// is connected and V - E + F = 2 - holes.
bool holes_are_disks(const TriMesh& m, const std::vector<char>& removed, unsigned holes) {
  TriMesh kept;
  kept.positions = m.positions;
  for (std::size_t t = 0; t < m.triangle_count(); ++t)
    if (!removed[t]) kept.triangles.push_back(m.triangles[t]);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  std::vector<char> used(m.vertex_count(), 0);
  for (const Triangle& t : kept.triangles)
    for (int k = 0; k < 3; ++k) edges.push_back(std::minmax(t[k], t[(k + 1) % 3])), used[t[k]] = 1;
  std::sort(edges.begin(), edges.end());
  std::vector<unsigned> boundary(m.vertex_count(), 0);
  long unique = 0;
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    ++unique;
    if (j - i == 1) ++boundary[edges[i].first], ++boundary[edges[i].second];
    i = j;
  }
  const long unused = std::count(used.begin(), used.end(), 0);
  if (std::any_of(boundary.begin(), boundary.end(), [](unsigned b) { return b > 2; })) return false;
  if (connected_components(kept).count != static_cast<std::size_t>(unused) + 1) return false;
  const long euler = static_cast<long>(m.vertex_count()) - unused - unique + static_cast<long>(kept.triangle_count());
  return euler == 2 - static_cast<long>(holes);
}

// Triangles sharing an edge with each triangle of a closed mesh (three each).
std::vector<std::array<std::uint32_t, 3>> triangle_neighbours(const TriMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> owner;  // directed edge -> triangle
  for (std::uint32_t t = 0; t < m.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) owner[{m.triangles[t][k], m.triangles[t][(k + 1) % 3]}] = t;
  std::vector<std::array<std::uint32_t, 3>> out(m.triangle_count());
  for (std::uint32_t t = 0; t < m.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) out[t][k] = owner.at({m.triangles[t][(k + 1) % 3], m.triangles[t][k]});
  return out;
}

// Removes `count` small patches of triangles (vertices stay, so vertex ids do
// not change; a patch's inner vertices are left unused). Each patch grows from
// a random triangle over edge neighbours, nearest centroid first, until it
// covers a share of the surface area drawn from [size / 4, size]; a patch that
// would not leave a disk-shaped hole (it touches another hole, or cuts a thin
// limb) is drawn again, at most 20 times, then left out.
TriMesh punch_holes(const TriMesh& mesh, unsigned count, double size, Rng& rng) {
  if (count == 0) return mesh;
  const auto neighbours = triangle_neighbours(mesh);
  std::vector<double> area(mesh.triangle_count());
  for (std::size_t t = 0; t < area.size(); ++t) area[t] = triangle_area(mesh, t);
  const double total = std::accumulate(area.begin(), area.end(), 0.0);
  auto centroid = [&](std::uint32_t t) {
    const Triangle& tri = mesh.triangles[t];
    return (mesh.positions[tri[0]] + mesh.positions[tri[1]] + mesh.positions[tri[2]]) * (1.0 / 3);
  };
  std::vector<char> removed(mesh.triangle_count(), 0);
  unsigned made = 0;
  for (unsigned h = 0; h < count; ++h)
    for (int attempt = 0; attempt < 20; ++attempt) {
      const auto seed = static_cast<std::uint32_t>(rng.next() % mesh.triangle_count());
      const double target = rng.uniform(size / 4, size) * total;
      if (removed[seed]) continue;
      const Vec3 centre = centroid(seed);
      std::vector<char> trial = removed;
      using Item = std::pair<double, std::uint32_t>;
      std::priority_queue<Item, std::vector<Item>, std::greater<>> front;
      front.push({0, seed});
      for (double covered = 0; covered < target && !front.empty();) {
        const std::uint32_t t = front.top().second;
        front.pop();
        if (trial[t]) continue;
        trial[t] = 1;
        covered += area[t];
        for (std::uint32_t u : neighbours[t])
          if (!trial[u]) front.push({distance(centroid(u), centre), u});
      }
      if (holes_are_disks(mesh, trial, made + 1)) {
        removed = std::move(trial);
        ++made;
        break;
      }
    }
  TriMesh out;
  out.positions = mesh.positions;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
    if (!removed[t]) out.triangles.push_back(mesh.triangles[t]);
  return out;
}

struct Rig {
  TriMesh rest;
  std::vector<double> weights;
  double edge = 0;  // mean edge length of the rest mesh
};

constexpr double kVertexTargets[4] = {2200, 3300, 4600, 6000};

}  // namespace

namespace {

void check(const ArticulatedOptions& options) {
  if (options.poses_per_class == 0 || options.poses_per_class > 1000)
    throw InputError("synth --articulated: poses per class must be in [1, 1000]");
  if (!(options.detail >= 0.5 && options.detail <= 4))
    throw InputError("synth --articulated: detail must be in [0.5, 4]");
  if (options.tessellations < 1 || options.tessellations > 4)
    throw InputError("synth --articulated: tessellations must be in [1, 4]");
  if (options.holes > 50) throw InputError("synth --articulated: holes must be in [0, 50]");
  if (!(options.noise >= 0 && options.noise <= 0.5)) throw InputError("synth --articulated: noise must be in [0, 0.5]");
  if (!(options.hole_size >= 0.0005 && options.hole_size <= 0.05))
    throw InputError("synth --articulated: hole size must be in [0.0005, 0.05]");
  if (!(options.pose_scale >= 0.25 && options.pose_scale <= 2))
    throw InputError("synth --articulated: pose scale must be in [0.25, 2]");
}

double mean_edge_length(const TriMesh& m) {
  double sum = 0;
  for (const Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) sum += distance(m.positions[t[k]], m.positions[t[(k + 1) % 3]]);
  return sum / (3.0 * static_cast<double>(m.triangle_count()));
}

// The realism options on one posed shape, from a stream of its own (so they do not change its pose):
// holes, then Gaussian noise (so the holes are the same with or without noise).
TriMesh roughen(TriMesh mesh, const ArticulatedOptions& options, double edge, std::uint64_t stream_seed) {
  if (options.noise == 0 && options.holes == 0) return mesh;
  Rng rng(stream_seed);
  const std::uint64_t noise_seed = rng.next();
  mesh = punch_holes(mesh, options.holes, options.hole_size, rng);
  return options.noise > 0 ? add_gaussian_noise(mesh, options.noise * edge, noise_seed) : mesh;
}

}  // namespace

std::vector<std::string> articulated_character_names() { return catalogue(); }

ArticulatedCollection make_articulated_collection(const ArticulatedOptions& options) {
  check(options);
  const std::vector<std::size_t> chosen = selected_characters(options.characters);
  const std::size_t levels = options.tessellations, poses = options.poses_per_class, classes = chosen.size();
  std::vector<Character> characters;
  for (std::size_t index : chosen) characters.push_back(character(index));
  std::vector<Rig> rigs(classes * levels);
  tbb::parallel_for(std::size_t{0}, rigs.size(), [&](std::size_t g) {
    const Character& c = characters[g / levels];
    rigs[g].rest = mesh_with_target(c, kVertexTargets[g % levels] * options.detail, g % levels);
    rigs[g].weights = skin_weights(c, rigs[g].rest, 0.04);
    rigs[g].edge = mean_edge_length(rigs[g].rest);
  });
  ArticulatedCollection out;
  out.shapes.resize(classes * poses);
  tbb::parallel_for(std::size_t{0}, out.shapes.size(), [&](std::size_t i) {
    const std::size_t cls = i / poses, pose = i % poses, level = pose % levels;
    // The streams follow the character's place in the catalogue, not in the selection.
    const std::uint64_t key = 0x100000001b3ULL * (chosen[cls] * 1000003 + pose + 1);
    Rng stream(options.seed);
    // As synth.cpp, with a constant of its own so the streams differ from synth's.
    const std::uint64_t base = stream.next();
    Rng rng(base ^ key ^ 0xa271c0u);
    const Rig& rig = rigs[cls * levels + level];
    std::vector<Rigid> bones = random_pose(characters[cls], options.pose_scale, rng);
    const Rigid place = random_placement(rig.rest, rng);
    for (Rigid& b : bones) b = Rigid{qmul(place.q, b.q), rotate(place.q, b.t) + place.t};
    ArticulatedShape& s = out.shapes[i];
    s.class_name = characters[cls].name;
    s.group = ArticulatedGroupId(static_cast<std::uint32_t>(cls * levels + level));
    s.pose = static_cast<unsigned>(pose);
    s.tessellation = static_cast<unsigned>(level);
    s.mesh = roughen(skin(rig.rest, rig.weights, bones), options, rig.edge, base ^ key ^ 0x5ca11u);
  });
  for (const Character& c : characters) out.class_names.push_back(c.name);
  for (Rig& r : rigs) out.rest_meshes.push_back(std::move(r.rest));
  return out;
}

void write_articulated_collection(const std::filesystem::path& dir, const ArticulatedCollection& collection) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir.string() + ": cannot create directory: " + ec.message());
  std::vector<std::string> shape_classes;
  for (std::size_t i = 0; i < collection.shapes.size(); ++i) {
    save_mesh(dir / (std::to_string(i + 1) + ".off"), collection.shapes[i].mesh);
    shape_classes.push_back(collection.shapes[i].class_name);
  }
  write_psb_class_file(dir / "classes.cla", collection.class_names, shape_classes);
  std::ostringstream out;
  out << "# topomatch articulated correspondence 1\n"
      << "model\tclass\tgroup\trest_model\tpose\ttessellation\tvertices\ttriangles\n";
  std::map<ArticulatedGroupId, std::size_t> first;  // model id of the first shape of each group
  for (std::size_t i = 0; i < collection.shapes.size(); ++i) first.try_emplace(collection.shapes[i].group, i + 1);
  for (std::size_t i = 0; i < collection.shapes.size(); ++i) {
    const ArticulatedShape& s = collection.shapes[i];
    out << i + 1 << '\t' << s.class_name << '\t' << s.group.value << '\t' << first.at(s.group) << '\t' << s.pose << '\t'
        << s.tessellation << '\t' << s.mesh.vertex_count() << '\t' << s.mesh.triangle_count() << '\n';
  }
  write_file_safely(dir / "correspondence.tsv", out.str());
}

}  // namespace topomatch
