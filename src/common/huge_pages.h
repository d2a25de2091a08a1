#pragma once
// Large arrays that are read at random (the graph and the labels of mu's
// searches) backed by 2 MiB pages: a search on a 1,000,000-vertex graph
// touches more 4 KiB pages than the TLB holds (docs/performance.md).

#include <cstddef>
#include <vector>

namespace topomatch {

/// Asks the kernel to back the whole 2 MiB pages inside [data, data + bytes)
/// with huge pages when they are first touched (Linux transparent huge
/// pages, in "always" or "madvise" mode). Only a hint: memory already touched
/// keeps its pages, and elsewhere it does nothing. Never throws.
void advise_huge_pages(void* data, std::size_t bytes);

/// v.reserve(n), with the new storage advised for huge pages before anything
/// touches it; call it before resize or assign.
template <class T>
void reserve_huge(std::vector<T>& v, std::size_t n) {
  if (v.capacity() >= n) return;
  v.reserve(n);
  advise_huge_pages(v.data(), n * sizeof(T));
}

}  // namespace topomatch
