// Wavefront OBJ: `v` and `f` statements (polygons, v/vt/vn forms, negative
// relative indices, `\` line continuation); everything else is skipped.

#include <cmath>
#include <limits>

#include "mesh/io_detail.h"

namespace topomatch::detail {

TriMesh parse_obj(std::string_view text, std::string_view name) {
  if (looks_binary(text)) throw_input_error(name, "binary data, not an OBJ file");
  TextReader r(text, name, '#');
  TriMesh mesh;
  PolygonSoup soup;
  std::vector<std::size_t> face_lines;  // for index errors found after reading
  while (!r.at_end()) {
    const std::string_view keyword = r.token("statement");
    if (keyword == "v") {
      Vec3 p{};
      for (double& c : p) {
        std::string_view t = r.token_on_line();
        if (t.empty()) r.fail("vertex needs 3 coordinates");
        if (!parse_double(t, c)) r.fail(fmt::format("invalid vertex coordinate '{}'", t.substr(0, 24)));
      }
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
        r.fail(fmt::format("vertex {} has a NaN or Inf coordinate", mesh.positions.size() + 1));
      if (mesh.positions.size() == std::numeric_limits<std::uint32_t>::max()) r.fail("too many vertices");
      if (std::string problem = mesh_size_problem(mesh.positions.size() + 1, 0); !problem.empty()) r.fail(problem);
      mesh.positions.push_back(p);
    } else if (keyword == "f" || keyword == "fo") {
      const std::size_t first = soup.indices.size();
      const std::size_t line = r.line();
      for (;;) {
        std::string_view t = r.token_on_line();
        if (t.empty()) break;
        if (t == "\\") {  // continuation
          r.skip_line();
          continue;
        }
        std::string_view head = t.substr(0, t.find('/'));
        std::int64_t idx = 0;
        if (!parse_int(head, idx)) r.fail(fmt::format("invalid face index '{}'", t.substr(0, 24)));
        if (idx == 0) r.fail("face index 0 (OBJ indices start at 1)");
        // Negative indices count back from the last vertex defined so far.
        const std::int64_t resolved = idx > 0 ? idx - 1 : static_cast<std::int64_t>(mesh.positions.size()) + idx;
        if (resolved < 0 || resolved > std::numeric_limits<std::uint32_t>::max())
          r.fail(fmt::format("face index {} out of range ({} vertices so far)", idx, mesh.positions.size()));
        soup.indices.push_back(static_cast<std::uint32_t>(resolved));
        if (std::string problem = polygon_problem(soup.face_count(), soup.indices.size() - first); !problem.empty())
          r.fail(problem);
      }
      if (soup.indices.size() - first < 3)
        r.fail(fmt::format("face has {} vertices (at least 3 needed)", soup.indices.size() - first));
      soup.offsets.push_back(soup.indices.size());
      face_lines.push_back(line);
      // A face of k corners becomes k - 2 triangles.
      if (std::string problem = mesh_size_problem(0, soup.indices.size() - 2 * soup.face_count()); !problem.empty())
        r.fail(problem);
      continue;  // the line end was reached by token_on_line
    }
    // Lines, points, groups, materials, texture coordinates, normals, curves: not needed.
    r.skip_line();
  }
  // Positive indices may refer to vertices defined later in the file: check at the end.
  for (std::size_t f = 0; f < soup.face_count(); ++f)
    for (std::size_t k = soup.offsets[f]; k < soup.offsets[f + 1]; ++k)
      if (soup.indices[k] >= mesh.positions.size())
        throw_input_error(name, fmt::format("line {}: face index {} out of range ({} vertices)", face_lines[f],
                                            std::uint64_t{soup.indices[k]} + 1, mesh.positions.size()));
  triangulate_soup(mesh.positions, soup, mesh.triangles);
  return mesh;
}

}  // namespace topomatch::detail
