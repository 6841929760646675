#pragma once

// The viewer's JavaScript: viewer/src/main.js with three.js, bundled by esbuild into one
// minified IIFE at build time (viewer/bundle.mjs generates the definition).

#include <string_view>

namespace ctamp {

/// The bundled viewer script, to be inlined into a <script> element.
std::string_view ViewerBundle();

}  // namespace ctamp
