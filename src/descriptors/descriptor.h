#pragma once
// The shape descriptors a database can hold and search by: the MRG of
// Topology Matching (reeb/, matched by match/) and the D2 shape distribution
// baseline (descriptors/d2.h).

#include <string>

namespace topomatch {

enum class Descriptor { mrg, d2 };

/// "mrg" or "d2".
const char* descriptor_name(Descriptor d);

/// Parses "mrg" or "d2"; throws InputError otherwise.
Descriptor parse_descriptor(const std::string& text);

}  // namespace topomatch
