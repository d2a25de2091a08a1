#pragma once
// Reading and writing triangle meshes (docs/mesh-input.md).
//
// Readers: OFF, OBJ, PLY (ASCII, binary little/big endian, `face` and
// `tristrips` elements) and STL (ASCII, binary) are parsed by our own careful
// parsers; every other format assimp knows is read through assimp, whose
// library is opened on the first such file (never for the four). Any of
// them may be gzip-compressed (name ending in `.gz`, or detected by the gzip
// magic bytes). Polygons are triangulated (ear clipping). Nothing is welded or
// dropped: that is clean_mesh's job (mesh/clean.h).

#include <cstddef>
#include <filesystem>
#include <span>
#include <string_view>

#include "mesh/mesh.h"

namespace topomatch {

/// Loads the mesh at `path`; the format comes from the extension (case
/// insensitive, an outer `.gz` is stripped). The result has >= 1 triangle,
/// every index < vertex_count() and finite coordinates; several meshes of an
/// assimp scene are merged with their node transforms applied.
/// Throws InputError ("<path>: <reason>", one line) when the file is missing,
/// a directory, empty, of unknown extension, corrupt gzip, binary garbage,
/// truncated, has wrong counts, out-of-range indices, NaN/Inf coordinates,
/// or no triangles, when a limit of input_limits() (common/limits.h) is hit
/// (file or decompressed size, vertices, triangles, polygon corners; the
/// message names the --max-* option), and, for formats other than
/// OFF/OBJ/PLY/STL, when libassimp cannot be loaded (naming it and its Debian
/// package libassimp5). gzip input is inflated in chunks and its first 64 KiB
/// are checked for the named format before the rest is read.
TriMesh load_mesh(const std::filesystem::path& path);

/// Same as load_mesh for bytes already in memory; `name` supplies the
/// extension and is the file name used in error messages.
TriMesh load_mesh_from_memory(std::span<const std::byte> bytes, std::string_view name);

/// Writes `mesh` in the format named by the extension: .off (ASCII), .obj,
/// .ply (binary little endian, double coordinates), .stl (binary, float
/// coordinates); with a further `.gz` the file is gzip-compressed.
/// OFF, OBJ and PLY keep coordinates bit for bit. Precondition: indices are
/// < vertex_count(). Written by write_file_safely (common/safe_write.h).
/// Throws InputError on an unknown extension or when the file cannot be
/// written or is not a regular file.
void save_mesh(const std::filesystem::path& path, const TriMesh& mesh);

/// True if load_mesh accepts this extension (given with or without the dot,
/// any case, without `.gz`), e.g. "off", ".PLY", "dae". For extensions other
/// than the four own formats it asks assimp, loading libassimp; throws
/// InputError ("mesh input: cannot load libassimp.so.5 ...") when that fails.
bool is_mesh_extension_supported(std::string_view extension);

}  // namespace topomatch
