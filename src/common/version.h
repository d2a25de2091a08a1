#pragma once

namespace topomatch {

/// The library's version, as printed by `topomatch --version`.
const char* version_string();

}  // namespace topomatch
