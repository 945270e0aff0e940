#pragma once
/// @file
/// Small text helpers shared by the parsers.

#include <string>
#include <string_view>

namespace opapack {

/// `text` with A-Z mapped to a-z and every other byte kept (names, extensions, CSV keywords).
std::string ascii_lower(std::string_view text);

}  // namespace opapack
