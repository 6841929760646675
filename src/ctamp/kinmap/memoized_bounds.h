#pragma once

// A memory of KinematicBounds::Linearize answers for one search. The filterings of one search
// ask for the same (arm, pair, box) again and again: the initial filtering linearises every
// kinematic constraint once per domain of the list, on the same initial boxes, and every
// filtering during the search starts by linearising every constraint on its current box,
// which for the actions the last assignment did not touch is the box the previous filtering
// left. Linearize is a function of its arguments, so answering from memory changes no bound.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>

#include "ctamp/kinmap/kinematic_bounds.h"

namespace ctamp {

/// KinematicBounds that answers a repeated Linearize from memory and asks `inner` otherwise.
/// Same answers as `inner` bit for bit (boxes match exactly, never within a tolerance). Not
/// thread-safe: one per search thread. `inner` is borrowed and must outlive it.
class MemoizedBounds final : public KinematicBounds {
 public:
  /// @param capacity  answers remembered; when full, the memory is cleared. >= 1.
  explicit MemoizedBounds(const KinematicBounds& inner, std::size_t capacity = 4096);

  /// `inner.Linearize(arm, pair, box)`, from memory when asked before. Exceptions of `inner`
  /// pass through (and are not remembered).
  LinearBounds Linearize(Arm arm, std::string_view pair, const Box3& box) const override;

  /// Linearize calls answered from memory, and passed to `inner`.
  std::int64_t hits() const { return hits_; }
  std::int64_t misses() const { return misses_; }

 private:
  struct Key {
    int arm = 0;
    std::string pair;
    std::array<double, 6> box{};
    bool operator==(const Key& other) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& key) const;
  };

  const KinematicBounds& inner_;
  const std::size_t capacity_;
  mutable std::unordered_map<Key, LinearBounds, KeyHash> memory_;
  mutable std::int64_t hits_ = 0;
  mutable std::int64_t misses_ = 0;
};

}  // namespace ctamp
