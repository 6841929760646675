#pragma once

// Sharding for clusters: the K-th of N disjoint slices of a piece of work (experiment runs,
// kinematic-map build units), so that N jobs of a Slurm array each do one slice and a merge
// puts them together. The slices are contiguous and cover the work exactly once.

#include <string>
#include <string_view>

namespace ctamp {

/// Slice `index` (0-based) of `count`. The default is the whole work.
struct Shard {
  int index = 0;  ///< 0 <= index < count
  int count = 1;  ///< >= 1

  /// True for the default, unsharded slice 0/1.
  bool whole() const { return count == 1; }
  /// The first item of this slice of `items` items: floor(index * items / count).
  int First(int items) const;
  /// One past the last: First of the next slice. Slices differ in size by at most one item;
  /// a slice is empty when count > items.
  int Last(int items) const { return Shard{index + 1, count}.First(items); }
  /// "K/N".
  std::string ToString() const;
  /// @throws InputError ("--shard", field "shard") unless 0 <= index < count and count >= 1.
  void Validate() const;
};

/// Parses "K/N" (0 <= K < N, e.g. "0/4" ... "3/4" for the four tasks of `sbatch --array=0-3`).
/// @throws InputError ("--shard") for anything else.
Shard ParseShard(std::string_view text);

}  // namespace ctamp
