#pragma once
/// @file
/// Lookup of a named entry (a method, an experiment) in a registry, with the one error message
/// every command gives for an unknown name.

#include <initializer_list>
#include <string>

#include "opapack/core/error.hpp"

namespace opapack {

/// The names of `items` (anything with a `name` member), comma-separated.
template <class Items>
std::string joined_names(const Items& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item.name;
  return out;
}

/// The entry of `items` whose `name` is `name`.
/// @throws Error (usage) "unknown <what> '<name>' (known: <names>)" when no entry has it.
template <class Items>
const auto& find_named(const Items& items, const std::string& name, const std::string& what) {
  for (const auto& item : items) {
    if (item.name == name) return item;
  }
  throw_usage("unknown " + what + " '" + name + "' (known: " + joined_names(items) + ")");
}

/// Checks a choice among fixed names (a mode, a backend).
/// @throws Error (usage) "unknown <what> '<value>' (known: <names>)" when `value` is none of them.
inline void require_one_of(const std::string& value, std::initializer_list<const char*> known, const std::string& what) {
  std::string names;
  for (const char* k : known) {
    if (value == k) return;
    names += (names.empty() ? "" : ", ") + std::string(k);
  }
  throw_usage("unknown " + what + " '" + value + "' (known: " + names + ")");
}

}  // namespace opapack
