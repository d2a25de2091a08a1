#pragma once
// The search index of a database: what `index` stores beside each MRG blob
// (range sums and the packed MRG, docs/database.md) and the search-ready
// entries built from stored rows (Database::load_entries).

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "db/database.h"
#include "db/search.h"
#include "reeb/mrg.h"

namespace topomatch {

/// Fills record.search_sums and record.search_mrg from `mrg` (its range sums
/// and packed form, each with a CRC32 trailer). Throws InputError naming the
/// record's path if the MRG is malformed.
void add_search_index(ModelRecord& record, const Mrg& mrg);

/// The entry of one row of Database::searchable: its index blobs checked
/// (CRC32, counts) and read, or its descriptor blob decoded (rows without an
/// index, and D2). `what` names the model in messages. Throws InputError on a
/// damaged blob or an MRG built with other parameters than `params`.
Entry entry_of_row(ModelRecord&& row, const DatabaseParams& params, const std::string& what);

/// A stored search_mrg blob read back (CRC32 checked). Throws InputError naming `what`.
/// The blob is taken (its payload becomes the PackedMrg's bytes, no copy).
PackedMrg packed_mrg_of_blob(std::vector<std::byte>&& blob, const std::string& what);

}  // namespace topomatch
