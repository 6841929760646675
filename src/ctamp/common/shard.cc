#include "ctamp/common/shard.h"

#include <charconv>
#include <cstdint>

#include "ctamp/common/error.h"

namespace ctamp {
namespace {

// The most shards anyone needs (Slurm's MaxArraySize defaults to 1001).
constexpr int kMaxShards = 1000000;

}  // namespace

int Shard::First(int items) const {
  return static_cast<int>(static_cast<std::int64_t>(index) * items / count);
}

std::string Shard::ToString() const { return std::to_string(index) + "/" + std::to_string(count); }

void Shard::Validate() const {
  if (count < 1 || count > kMaxShards || index < 0 || index >= count) {
    throw InputError(
        "--shard", 0, "shard",
        "expected K/N with 0 <= K < N <= " + std::to_string(kMaxShards) + ", got " + ToString());
  }
}

Shard ParseShard(std::string_view text) {
  const std::size_t slash = text.find('/');
  Shard s{-1, 0};
  const auto parse = [](std::string_view part, int* value) {
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), *value);
    return !part.empty() && ec == std::errc() && end == part.data() + part.size();
  };
  if (slash == std::string_view::npos || !parse(text.substr(0, slash), &s.index) ||
      !parse(text.substr(slash + 1), &s.count)) {
    throw InputError(
        "--shard", 0, "shard",
        "expected K/N (shard K of N, 0-based, e.g. 0/4), got '" + std::string(text) + "'");
  }
  s.Validate();
  return s;
}

}  // namespace ctamp
