#pragma once

// The per-cell arrays of a kinematic map: owned values (a build), or a read-only view of a
// memory-mapped map file (KinematicMaps::Load), which is then never copied: the 24 MB of the
// default robot's maps are used where the file's pages lie.

#include <algorithm>
#include <cstddef>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "ctamp/common/error.h"

namespace ctamp {

/// The values of one map's cells: a std::vector it owns, or a view of memory kept alive by a
/// shared owner (a mapped file). Reads are the same either way; writes (`operator[]` on a
/// non-const array, `assign`) turn a view into owned values first. A template over the two
/// element types of a map (flags and angles), not over scalar types.
template <typename T>
class CellArray {
 public:
  CellArray() = default;
  /// Owns `values`.
  CellArray(std::vector<T> values) : owned_(std::move(values)) { Point(); }  // NOLINT: implicit
  /// A view of `size` values at `data`, valid while `keeper` lives.
  CellArray(const T* data, std::size_t size, std::shared_ptr<const void> keeper)
      : keeper_(std::move(keeper)), data_(data), size_(size) {}
  CellArray(const CellArray& other) { *this = other; }
  CellArray& operator=(const CellArray& other) {
    if (this == &other) return *this;
    owned_ = other.owned_;
    keeper_ = other.keeper_;
    if (keeper_) {
      data_ = other.data_;
      size_ = other.size_;
    } else {
      Point();
    }
    return *this;
  }
  CellArray(CellArray&& other) noexcept { *this = std::move(other); }
  CellArray& operator=(CellArray&& other) noexcept {
    owned_ = std::move(other.owned_);
    keeper_ = std::move(other.keeper_);
    if (keeper_) {
      data_ = other.data_;
      size_ = other.size_;
    } else {
      Point();
    }
    other.Point();
    return *this;
  }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const T* data() const { return data_; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  /// Makes the values owned (copying a view), then gives write access.
  T& operator[](std::size_t i) {
    Own();
    return owned_[i];
  }
  /// n copies of value, owned.
  void assign(std::size_t n, const T& value) {
    keeper_.reset();
    owned_.assign(n, value);
    Point();
  }
  /// The values of [first, last), owned.
  template <typename It>
  void assign(It first, It last) {
    keeper_.reset();
    owned_.assign(first, last);
    Point();
  }
  /// True when the values are a view of memory owned elsewhere (a mapped file).
  bool is_view() const { return keeper_ != nullptr; }
  operator std::span<const T>() const { return {data_, size_}; }  // NOLINT: implicit
  /// The values as a vector (a copy).
  std::vector<T> ToVector() const { return {begin(), end()}; }

  friend bool operator==(const CellArray& a, const CellArray& b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end());
  }
  friend bool operator==(const CellArray& a, const std::vector<T>& b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end());
  }

 private:
  void Point() {
    data_ = owned_.data();
    size_ = owned_.size();
  }
  void Own() {
    if (!keeper_) return;
    owned_.assign(begin(), end());
    keeper_.reset();
    Point();
  }

  std::vector<T> owned_;
  std::shared_ptr<const void> keeper_;
  const T* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace ctamp
