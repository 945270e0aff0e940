#pragma once
/// @file
/// The opapack version and the git commit it was built from ("unknown" outside a checkout,
/// "<sha>-dirty" with uncommitted changes).

namespace opapack {
const char* version();
const char* git_commit();
}  // namespace opapack
