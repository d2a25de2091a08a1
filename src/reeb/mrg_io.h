#pragma once
// MRG files: a compact binary format (.tmrg) and JSON for people and tools.
// Byte layout and JSON schema: docs/mrg.md. Every reader checks every count
// and index, then runs validate_mrg, and throws InputError naming the file
// (or `what`) and the reason; it never crashes on bad input.

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "reeb/mrg.h"

namespace topomatch {

/// Binary format version written by encode_mrg. Version 2 added
/// params.denoise after shortcut_edges; version 3 params.area_bins after
/// denoise and, when it is not 0, Mrg::area_bins after the cross edges;
/// version 4 the choices of section 7 after area_bins: params.scalar_function,
/// params.height_axis and the attribute set (attribute_set, AttributeBit);
/// version 5 params.fill_holes after the attribute set. decode_mrg also reads
/// versions 1 (denoise 0), 2 (area_bins 0), 3 (mu, attributes a and l, and
/// the bins if area_bins > 0) and 4 (fill_holes 0). The JSON format has the
/// same versions.
inline constexpr std::uint32_t mrg_format_version = 5;

/// The 8 bytes every binary MRG file starts with.
inline constexpr std::string_view mrg_magic{"TMRG\r\n\x1a\n", 8};

/// Binary encoding: magic, version, flags, params, stats, nodes, edges, cross
/// edges, optional parts (if with_parts and mrg.has_parts()), CRC32 trailer.
/// Little-endian fixed-width fields; doubles bit-exact. Throws InputError if
/// `mrg` fails validate_mrg.
std::vector<std::byte> encode_mrg(const Mrg& mrg, bool with_parts = true);

/// Inverse of encode_mrg (versions 1 to 5). Throws InputError("<what>: <reason>") on a wrong
/// magic, unsupported version, a negative or non-finite denoise or fill_holes, checksum mismatch, truncation, a count
/// larger than the remaining bytes, a scalar function or attribute this build does not know, an attribute set other
/// than the parameters give, or any validate_mrg violation.
Mrg decode_mrg(std::span<const std::byte> bytes, const std::string& what = "MRG");

/// MrgParams as the JSON object mrg_to_json writes under "params" (also used
/// by `info --json`, JSON results' "made_with" and the database's meta):
/// {"rnum", "base_radius_factor", "resample", "resample_factor",
/// "shortcut_edges", "denoise", "fill_holes" (only when not 0), "area_bins"}, then "scalar_function" (a name)
/// and "height_axis" ([x, y, z]) only when the scalar function is not mu, so
/// that the outputs of the paper's function read as before.
nlohmann::ordered_json mrg_params_to_json(const MrgParams& params);

/// Inverse of mrg_params_to_json for the "params" of a file of format
/// `version`: the keys that version recorded are required, later ones are
/// optional (absent: today's default, e.g. denoise 0 before version 2), an
/// absent "scalar_function" is mu. Checks the ranges the readers check (rnum,
/// denoise, fill_holes, area_bins) and the name of the scalar function; throws
/// InputError("<what>: <reason>").
MrgParams mrg_params_from_json(const nlohmann::ordered_json& params, std::uint32_t version, const std::string& what);

/// JSON text {"format": "topomatch-mrg", "version": 4, "params", "attributes"
/// (["a", "l"], then "bins" with area bins), "stats",
/// "levels": [{"level", "nodes": [...]}], "edges", "cross_edges", "parts"?};
/// each node has "bins" when params.area_bins is not 0.
/// indent < 0 gives one line. Doubles round-trip bit-exactly. Throws
/// InputError if `mrg` fails validate_mrg.
std::string mrg_to_json(const Mrg& mrg, bool with_parts = true, int indent = -1);

/// Inverse of mrg_to_json; also reads versions 1 (no params.denoise: 0), 2
/// (no params.area_bins: 0) and 3 (no "attributes": mu, a and l, bins).
/// Throws InputError("<what>: <reason>") on malformed
/// JSON, a wrong format tag or version, a missing or mistyped field, an id
/// out of range, an unknown scalar function or attribute, or any
/// validate_mrg violation.
Mrg mrg_from_json(std::string_view text, const std::string& what = "MRG");

/// Writes `mrg` to `path`: JSON if the extension is .json (any case) or
/// `path` is "-" (standard output), binary otherwise (.tmrg suggested).
/// Written by write_file_safely (common/safe_write.h): a failed write leaves
/// no partial file; devices, FIFOs and directories are refused. Throws
/// InputError naming `path` and the reason.
void save_mrg(const std::filesystem::path& path, const Mrg& mrg, bool with_parts = true);

/// Reads a file written by save_mrg, detecting the format from its content.
/// Throws InputError("<path>: <reason>").
Mrg load_mrg(const std::filesystem::path& path);

/// True if `path` is a readable file starting with the binary magic, or a JSON
/// object whose first key is "format": "topomatch-mrg". Never throws.
bool looks_like_mrg_file(const std::filesystem::path& path);

/// True if `path` names an MRG file: its extension is .tmrg or .json, or it
/// is a regular file that looks_like_mrg_file. Never throws.
bool is_mrg_file(const std::filesystem::path& path);

}  // namespace topomatch
