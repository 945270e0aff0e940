#pragma once
/// @file
/// Small text helpers shared by the parsers.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace opapack {

/// `text` with A-Z mapped to a-z and every other byte kept (names, extensions, CSV keywords).
std::string ascii_lower(std::string_view text);

/// Standard base64 (RFC 4648, with '=' padding) of `size` bytes.
std::string base64_encode(const void* data, std::size_t size);
/// The bytes of standard base64 text, padded or not; nullopt when `text` holds a character
/// outside the alphabet, misplaced padding or a length that no encoding has.
std::optional<std::string> base64_decode(std::string_view text);

}  // namespace opapack
