#include "ctamp/kinmap/memoized_bounds.h"

#include <bit>
#include <functional>

#include "ctamp/common/error.h"

namespace ctamp {

MemoizedBounds::MemoizedBounds(const KinematicBounds& inner, std::size_t capacity)
    : inner_(inner), capacity_(capacity) {
  CTAMP_DEMAND(capacity >= 1);
}

std::size_t MemoizedBounds::KeyHash::operator()(const Key& key) const {
  std::size_t h = std::hash<std::string>()(key.pair) ^ static_cast<std::size_t>(key.arm);
  for (const double v : key.box) {
    h ^= std::hash<std::uint64_t>()(std::bit_cast<std::uint64_t>(v)) + 0x9e3779b97f4a7c15ULL +
         (h << 6) + (h >> 2);
  }
  return h;
}

LinearBounds MemoizedBounds::Linearize(Arm arm, std::string_view pair, const Box3& box) const {
  // -0.0 becomes 0.0: equal keys must hash alike.
  const auto bits = [](double v) { return v == 0 ? 0.0 : v; };
  Key key{.arm = Index(arm),
          .pair = std::string(pair),
          .box = {bits(box.lo.x()), bits(box.lo.y()), bits(box.lo.z()), bits(box.hi.x()),
                  bits(box.hi.y()), bits(box.hi.z())}};
  // A NaN never equals itself: such a box is always passed on (and `inner` rejects it).
  if (const auto it = memory_.find(key); it != memory_.end()) {
    ++hits_;
    return it->second;
  }
  ++misses_;
  const LinearBounds bounds = inner_.Linearize(arm, pair, box);
  if (memory_.size() >= capacity_) memory_.clear();
  memory_.emplace(std::move(key), bounds);
  return bounds;
}

}  // namespace ctamp
