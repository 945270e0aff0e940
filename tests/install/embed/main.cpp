// Prints the version, the commit and the size of the built-in catalog: enough to show that an
// embedded opapack configures, generates its version source and links. Built with
// -DOPAPACK_BUILD_VIEWER=OFF, it also shows that viz works without the viewer page and says so.
#include <cstdio>

#include "opapack/catalog/catalog.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/version.hpp"
#include "opapack/viz/viewer.hpp"

int main() {
  std::printf("opapack %s (%s): %zu built-in objects\n", opapack::version(), opapack::git_commit(),
              opapack::catalog::builtin_catalog().objects().size());
  if (opapack::viz::viewer_available()) {
    std::printf("viewer: available\n");
    return 0;
  }
  try {
    opapack::viz::viewer_html(nlohmann::json::object());
    std::printf("viewer: missing, but viewer_html did not throw\n");
    return 1;
  } catch (const opapack::Error& e) {
    std::printf("viewer: left out (%s)\n", e.what());
  }
  return 0;
}
