#pragma once
// What a build calls itself: the project's version is GRANSPH_VERSION (a compile definition);
// the commit is read at build time (cmake/git_describe.cmake), not when the build was configured.

namespace gransph {

/// `git describe --always --dirty` of the source tree at the last build ("unknown" outside a
/// git clone).
const char* git_describe();

}  // namespace gransph
