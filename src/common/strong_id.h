#pragma once
// Typed indices, so that an R-node id cannot be passed where a triangle id is meant.

#include <compare>
#include <cstdint>
#include <functional>
#include <limits>

namespace topomatch {

template <class Tag>
struct StrongId {
  static constexpr std::uint32_t invalid_value = std::numeric_limits<std::uint32_t>::max();
  std::uint32_t value = invalid_value;

  constexpr StrongId() = default;
  constexpr explicit StrongId(std::uint32_t v) : value(v) {}
  constexpr bool valid() const { return value != invalid_value; }
  constexpr std::size_t index() const { return value; }
  friend constexpr auto operator<=>(StrongId, StrongId) = default;
};

}  // namespace topomatch

template <class Tag>
struct std::hash<topomatch::StrongId<Tag>> {
  std::size_t operator()(topomatch::StrongId<Tag> id) const noexcept { return std::hash<std::uint32_t>{}(id.value); }
};
