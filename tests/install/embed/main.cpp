// Prints the version, the commit and the size of the built-in catalog: enough to show that an
// embedded opapack configures, generates its version source and links.
#include <cstdio>

#include "opapack/catalog/catalog.hpp"
#include "opapack/core/version.hpp"

int main() {
  std::printf("opapack %s (%s): %zu built-in objects\n", opapack::version(), opapack::git_commit(),
              opapack::catalog::builtin_catalog().objects().size());
  return 0;
}
