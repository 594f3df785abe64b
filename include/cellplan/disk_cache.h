// The folder where what is slow to compute and depends only on file contents is kept
// between runs: the meshes' convex covers (convex_cover.h) and the expanded xacro
// descriptions (xacro.h). Each entry is keyed by a hash of what it was computed from and
// written to a temporary file, then renamed; an entry that cannot be read or written
// costs time, never correctness.
#pragma once

#include <string>

namespace cellplan {

/// The cache folder: $CELLPLAN_CACHE_DIR, else $XDG_CACHE_HOME/cellplan, else
/// $HOME/.cache/cellplan; "" (no cache) when none is set or CELLPLAN_CACHE_DIR is "off".
std::string default_cache_dir();

/// `folder` and the folders above it created where missing (mkdir -p); false when it
/// cannot be.
bool make_folders(const std::string& folder);

}  // namespace cellplan
