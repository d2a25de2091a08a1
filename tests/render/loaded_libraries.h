#pragma once
// Which shared objects the test process has mapped: the render layer opens
// OSMesa and cairo on first use, so the test binaries do not link them.

#include <link.h>

#include <string>

namespace topomatch::testing {

/// Whether a shared object whose path contains `part` is mapped into this process.
inline bool is_loaded(const std::string& part) {
  struct Query {
    const std::string* part;
    bool found = false;
  } query{&part};
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* data) {
        auto* q = static_cast<Query*>(data);
        if (info->dlpi_name && std::string(info->dlpi_name).find(*q->part) != std::string::npos) q->found = true;
        return 0;
      },
      &query);
  return query.found;
}

}  // namespace topomatch::testing
