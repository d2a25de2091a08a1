#include "db/entries.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <zlib.h>

#include <cstdint>

#include "common/error.h"
#include "reeb/mrg_io.h"

namespace topomatch {

namespace {

std::uint32_t crc32_of(std::span<const std::byte> bytes) {
  const uLong crc = crc32_z(0L, Z_NULL, 0);
  return static_cast<std::uint32_t>(crc32_z(crc, reinterpret_cast<const Bytef*>(bytes.data()), bytes.size()));
}

std::vector<std::byte> with_crc(std::vector<std::byte> bytes) {
  const std::uint32_t crc = crc32_of(bytes);
  for (int k = 0; k < 4; ++k) bytes.push_back(std::byte(static_cast<std::uint8_t>(crc >> (8 * k))));
  return bytes;
}

// The payload of a blob written by with_crc; throws InputError if it fails its CRC.
std::span<const std::byte> checked_payload(std::span<const std::byte> blob, const std::string& what, const char* kind) {
  if (blob.size() < 4) throw InputError(fmt::format("{}: {} missing or truncated", what, kind));
  const std::span<const std::byte> payload = blob.first(blob.size() - 4);
  std::uint32_t stored = 0;
  for (int k = 0; k < 4; ++k)
    stored |= std::uint32_t{std::to_integer<std::uint8_t>(blob[payload.size() + k])} << (8 * k);
  if (stored != crc32_of(payload)) throw InputError(fmt::format("{}: {} fails its checksum", what, kind));
  return payload;
}

}  // namespace

void add_search_index(ModelRecord& record, const Mrg& mrg) {
  const PreparedMrg prepared(mrg, record.path);
  record.search_sums = with_crc(CompactRangeSums(range_sums(prepared)).bytes());
  const PackedMrg packed = PackedMrg::pack(mrg, record.path);
  record.search_mrg = with_crc({packed.bytes().begin(), packed.bytes().end()});
}

PackedMrg packed_mrg_of_blob(std::vector<std::byte>&& blob, const std::string& what) {
  const std::size_t payload = checked_payload(blob, what, "the packed MRG of the search index").size();
  blob.resize(payload);
  return PackedMrg::from_bytes(std::move(blob), what);
}

Entry entry_of_row(ModelRecord&& row, const DatabaseParams& params, const std::string& what) {
  Entry e;
  if (!row.search_sums.empty()) {
    e.sums = CompactRangeSums::from_bytes(checked_payload(row.search_sums, what, "the range sums of the search index"),
                                          what);
    if (!row.search_mrg.empty()) {
      e.mrg = packed_mrg_of_blob(std::move(row.search_mrg), what);
      if (e.mrg.rnum() != params.mrg.rnum || e.sums.bin_count() != params.mrg.area_bins)
        throw InputError(what + ": search index built with other MRG parameters than the database's");
    }
    e.has_mrg = true;
  } else if (!row.mrg.empty()) {
    const Mrg mrg = decode_mrg(row.mrg, what);
    if (!(mrg.params == params.mrg)) throw InputError(what + ": built with other MRG parameters than the database's");
    e = make_entry({}, {}, mrg);
  } else {
    e.d2 = decode_d2(row.d2, what);
  }
  e.name = std::move(row.name);
  e.path = std::move(row.path);
  return e;
}

std::vector<Entry> Database::load_entries(Descriptor descriptor, std::size_t* missing, bool with_mrgs) const {
  std::vector<ModelRecord> rows = searchable(descriptor, with_mrgs, missing);
  std::vector<Entry> entries(rows.size());
  tbb::parallel_for(std::size_t(0), rows.size(), [&](std::size_t i) {
    const std::string what = fmt::format("{}: model '{}' ({})", path_.string(), rows[i].name, rows[i].path);
    try {
      entries[i] = entry_of_row(std::move(rows[i]), params_, what);
      if (with_mrgs && descriptor == Descriptor::mrg && entries[i].mrg.empty())
        throw InputError(what + ": the packed MRG of the search index is missing");
    } catch (const InputError& err) {
      throw DatabaseError(
          fmt::format("damaged descriptor: {}; run `topomatch index` on its file again to rebuild it", err.what()));
    }
  });
  return entries;
}

PackedMrg Database::fetch_packed_mrg(const Entry& entry) const {
  if (!entry.mrg.empty()) return entry.mrg;
  const std::string what = fmt::format("{}: model '{}' ({})", path_.string(), entry.name, entry.path);
  try {
    std::vector<std::byte> blob = stored_packed_mrg(entry.path);
    if (blob.empty()) throw InputError(what + ": the packed MRG of the search index is missing");
    PackedMrg packed = packed_mrg_of_blob(std::move(blob), what);
    if (packed.rnum() != params_.mrg.rnum)
      throw InputError(what + ": search index built with other MRG parameters than the database's");
    return packed;
  } catch (const InputError& err) {
    throw DatabaseError(
        fmt::format("damaged descriptor: {}; run `topomatch index` on its file again to rebuild it", err.what()));
  }
}

}  // namespace topomatch
