#pragma once

// What built this ctamp: recorded in outputs that must not be mixed across builds
// (experiment shards, kinematic-map shards).

#include <string_view>

namespace ctamp {

/// The git commit the library was built from (40 hex digits, "-dirty" appended when tracked
/// files differed from it at build time), or "unknown" when built outside a git checkout.
std::string_view BuildCommit();

}  // namespace ctamp
