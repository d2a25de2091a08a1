// Object File Format (Geomview OFF), ASCII: [ST][C][N][4][n]OFF headers.

#include <cmath>
#include <limits>

#include "mesh/io_detail.h"

namespace topomatch::detail {

namespace {

bool consume(std::string_view& s, std::string_view prefix) {
  if (s.substr(0, prefix.size()) != prefix) return false;
  s.remove_prefix(prefix.size());
  return true;
}

// Lower bound on the bytes `count` records of at least `tokens` tokens need.
bool fits(std::uint64_t count, std::uint64_t tokens, std::uint64_t& total) {
  std::uint64_t bytes = 0;
  if (__builtin_mul_overflow(count, 2 * tokens, &bytes)) return false;
  return !__builtin_add_overflow(total, bytes, &total);
}

}  // namespace

TriMesh parse_off(std::string_view text, std::string_view name) {
  TextReader r(text, name, '#');
  if (r.at_end()) throw_input_error(name, "empty OFF file");
  const std::string_view header = r.token("OFF header");
  std::string_view h = header;
  consume(h, "ST");
  consume(h, "C");
  consume(h, "N");
  const bool homogeneous = consume(h, "4");
  const bool has_dimension = consume(h, "n");
  if (h != "OFF") {
    if (looks_binary(text)) throw_input_error(name, "binary data, not an OFF file");
    throw_input_error(name, "not an OFF file (no OFF header keyword)");
  }
  std::uint64_t dimension = 3;
  if (has_dimension) dimension = r.read_uint("dimension");
  if (dimension != 3) r.fail(fmt::format("{}-dimensional OFF is not supported", dimension));
  // Counts follow on the header line or the next one; "OFF BINARY" is a different format.
  std::string_view next = r.token("vertex count");
  if (next == "BINARY") r.fail("binary OFF is not supported");
  std::uint64_t nv = 0;
  if (!parse_uint(next, nv)) r.fail("invalid vertex count");
  const std::uint64_t nf = r.read_uint("face count");
  if (std::string_view ne = r.token_on_line(); !ne.empty()) {
    std::uint64_t edges = 0;
    if (!parse_uint(ne, edges)) r.fail("invalid edge count");
  }
  r.skip_line();
  if (looks_binary(text)) throw_input_error(name, "binary data in an ASCII OFF file");

  const std::uint64_t coords = homogeneous ? 4 : 3;
  std::uint64_t need = 0;
  if (nv > std::numeric_limits<std::uint32_t>::max() || !fits(nv, coords, need) || !fits(nf, 1, need) ||
      need > r.remaining() + 1)
    r.fail(fmt::format("header claims {} vertices and {} faces but only {} bytes follow (wrong counts or truncated)",
                       nv, nf, r.remaining()));
  if (std::string problem = mesh_size_problem(nv, nf); !problem.empty()) r.fail("header claims " + problem);

  TriMesh mesh;
  mesh.positions.resize(nv);
  for (std::uint64_t i = 0; i < nv; ++i) {
    Vec3& p = mesh.positions[i];
    for (double& c : p) c = r.read_double("vertex coordinate");
    if (homogeneous) {
      const double w = r.read_double("vertex w coordinate");
      if (w == 0) r.fail(fmt::format("vertex {} has w = 0", i));
      p = p * (1.0 / w);
    }
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      r.fail(fmt::format("vertex {} has a NaN or Inf coordinate", i));
    r.skip_line();  // colours, normals, texture coordinates
  }
  // Every vertex is known before the faces: each face is triangulated as it
  // is read, in file order (the same triangles as collecting them first).
  mesh.triangles.reserve(nf);  // nf is bounded by the bytes present (above)
  std::vector<std::uint32_t> face;
  for (std::uint64_t f = 0; f < nf; ++f) {
    const std::uint64_t k = r.read_uint("face vertex count");
    if (k < 3) r.fail(fmt::format("face {} has {} vertices (at least 3 needed)", f, k));
    if (k > r.remaining()) r.fail(fmt::format("face {} claims {} vertices (truncated or wrong counts)", f, k));
    if (std::string problem = polygon_problem(f, k); !problem.empty()) r.fail(problem);
    face.clear();
    for (std::uint64_t j = 0; j < k; ++j) {
      const std::uint64_t idx = r.read_uint("vertex index");
      if (idx >= nv) r.fail(fmt::format("face {}: vertex index {} out of range ({} vertices)", f, idx, nv));
      face.push_back(static_cast<std::uint32_t>(idx));
    }
    triangulate_polygon(mesh.positions, face, mesh.triangles);
    if (std::string problem = mesh_size_problem(nv, mesh.triangles.size()); !problem.empty())
      r.fail("after triangulation: " + problem);
    r.skip_line();  // face colour
  }
  if (!r.at_end()) r.fail("data after the last face (wrong counts?)");
  return mesh;
}

}  // namespace topomatch::detail
