#pragma once
/// @file
/// Where opapack's read-only files are: the data folder (the recogniser's labelled examples, the
/// YCB property table) and the models folder (`<models>/<method>/model.pt`). Nothing of the
/// source tree is compiled in, so a build tree and an installed copy each find their own files.

#include <filesystem>
#include <vector>

namespace opapack {

/// The folders searched for `share/opapack/<what>`, first found wins:
/// 1. the environment variable (`$OPAPACK_DATA` for "data", `$OPAPACK_MODELS` for "models");
/// 1b. `<share hint>/<what>`, when a library loaded into another program (the Python module,
///    whose running program is the interpreter) named its own share folder (set_share_hint);
/// 2. `<folder of the running program>/../share/opapack/<what>`: an installed `bin/opapack`,
///    and a build tree's `tests/` and `benchmarks/` programs;
/// 3. `<folder of the running program>/share/opapack/<what>`: a build tree's `opapack`, whose
///    `share/opapack` links to the source tree's `data/` and `models/` (made by CMake);
/// 4. `<install prefix>/share/opapack/<what>`, the prefix configured at build time, for programs
///    of other projects linked against an installed opapack.
/// The candidates in that order; entries 2 and 3 are left out when the program's own path is
/// unknown. `what` is "data" or "models".
std::vector<std::filesystem::path> share_candidates(const char* what);

/// Names the `share/opapack` folder that belongs to this copy of the libraries, searched after
/// the environment variables. Thread-safe; an empty path removes the hint.
void set_share_hint(const std::filesystem::path& share_opapack);

/// The first candidate that exists, else the first candidate (so that an error opening a file
/// in it names where opapack looked first).
std::filesystem::path data_dir();
std::filesystem::path models_dir();

}  // namespace opapack
