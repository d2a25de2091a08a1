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
/// params.denoise after shortcut_edges; decode_mrg also reads version 1
/// (denoise 0). The JSON format has the same versions.
inline constexpr std::uint32_t mrg_format_version = 2;

/// The 8 bytes every binary MRG file starts with.
inline constexpr std::string_view mrg_magic{"TMRG\r\n\x1a\n", 8};

/// Binary encoding: magic, version, flags, params, stats, nodes, edges, cross
/// edges, optional parts (if with_parts and mrg.has_parts()), CRC32 trailer.
/// Little-endian fixed-width fields; doubles bit-exact. Throws InputError if
/// `mrg` fails validate_mrg.
std::vector<std::byte> encode_mrg(const Mrg& mrg, bool with_parts = true);

/// Inverse of encode_mrg (versions 1 and 2). Throws InputError("<what>: <reason>") on a wrong
/// magic, unsupported version, a negative or non-finite denoise, checksum mismatch, truncation, a count larger
/// than the remaining bytes, or any validate_mrg violation.
Mrg decode_mrg(std::span<const std::byte> bytes, const std::string& what = "MRG");

/// MrgParams as the JSON object mrg_to_json writes under "params" (also used
/// by the CLI): {"rnum", "base_radius_factor", "resample", "resample_factor",
/// "shortcut_edges", "denoise"}.
nlohmann::ordered_json mrg_params_to_json(const MrgParams& params);

/// JSON text {"format": "topomatch-mrg", "version": 2, "params", "stats",
/// "levels": [{"level", "nodes": [...]}], "edges", "cross_edges", "parts"?}.
/// indent < 0 gives one line. Doubles round-trip bit-exactly. Throws
/// InputError if `mrg` fails validate_mrg.
std::string mrg_to_json(const Mrg& mrg, bool with_parts = true, int indent = -1);

/// Inverse of mrg_to_json; also reads version 1 (no params.denoise: 0).
/// Throws InputError("<what>: <reason>") on malformed
/// JSON, a wrong format tag or version, a missing or mistyped field, an id
/// out of range, or any validate_mrg violation.
Mrg mrg_from_json(std::string_view text, const std::string& what = "MRG");

/// Writes `mrg` to `path`: JSON if the extension is .json (any case), binary
/// otherwise (.tmrg suggested). Writes a temporary file beside `path` and
/// renames it, so a failed write leaves no partial file. Throws InputError.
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
