#pragma once

// DepthSet: a set of actions by their index in the sequence, for culprit-directed
// backjumping (docs/search.md): a conflict set, or the actions whose choices determine one
// part of the world. The search copies and merges these sets at every instance it draws, so
// actions 0..63 live in one machine word (no allocation); longer sequences spill into more
// words.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ctamp {

/// A set of non-negative action indices.
class DepthSet {
 public:
  /// Adds action `d` (>= 0).
  void Insert(int d) {
    const std::size_t w = Word(d);
    if (w == 0) {
      low_ |= Bit(d);
      return;
    }
    if (w > high_.size()) high_.resize(w, 0);
    high_[w - 1] |= Bit(d);
  }
  /// Adds every action of `other`.
  void Merge(const DepthSet& other) {
    low_ |= other.low_;
    if (other.high_.size() > high_.size()) high_.resize(other.high_.size(), 0);
    for (std::size_t i = 0; i < other.high_.size(); ++i) high_[i] |= other.high_[i];
  }
  /// Removes action `d`; nothing for a negative `d` or one not in the set.
  void Erase(int d) {
    if (d < 0) return;
    const std::size_t w = Word(d);
    if (w == 0) {
      low_ &= ~Bit(d);
    } else if (w <= high_.size()) {
      high_[w - 1] &= ~Bit(d);
    }
  }
  /// Whether action `d` is in the set (false for a negative `d`).
  bool Contains(int d) const {
    if (d < 0) return false;
    const std::size_t w = Word(d);
    if (w == 0) return (low_ & Bit(d)) != 0;
    return w <= high_.size() && (high_[w - 1] & Bit(d)) != 0;
  }
  /// Whether the set holds no action.
  bool Empty() const {
    if (low_ != 0) return false;
    for (const std::uint64_t w : high_) {
      if (w != 0) return false;
    }
    return true;
  }
  /// Whether every action before `d` is in the set (true for d <= 0).
  bool HoldsAllBelow(int d) const {
    if (d <= 0) return true;
    const std::size_t full = Word(d);  // words that must be all ones
    const std::uint64_t ones = ~std::uint64_t{0};
    for (std::size_t w = 0; w < full; ++w) {
      const std::uint64_t word = w == 0 ? low_ : (w <= high_.size() ? high_[w - 1] : 0);
      if (word != ones) return false;
    }
    const unsigned rest = static_cast<unsigned>(d) % 64;
    if (rest == 0) return true;
    const std::uint64_t mask = (std::uint64_t{1} << rest) - 1;
    const std::uint64_t word = full == 0 ? low_ : (full <= high_.size() ? high_[full - 1] : 0);
    return (word & mask) == mask;
  }
  /// The set of every action before `d` (empty for d <= 0).
  static DepthSet Below(int d) {
    DepthSet s;
    for (int i = 0; i < d; ++i) s.Insert(i);
    return s;
  }

 private:
  static std::size_t Word(int d) { return static_cast<std::size_t>(d) / 64; }
  static std::uint64_t Bit(int d) { return std::uint64_t{1} << (static_cast<unsigned>(d) % 64); }

  std::uint64_t low_ = 0;            // actions 0..63
  std::vector<std::uint64_t> high_;  // word i: actions 64 (i + 1) .. 64 (i + 1) + 63
};

}  // namespace ctamp
