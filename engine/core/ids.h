// Identifiers of diagram files (block ids, port names, variable names, robot names): ASCII
// letters, digits and '_', not starting with a digit, at most 128 characters. Shared by the
// loader and the blocks that take names as parameters, so neither needs the other.
#pragma once

#include <string_view>

namespace formica {

inline bool is_valid_id(std::string_view id) {
  // ASCII only, whatever the locale: ids are the same in every program that reads the file.
  const auto letter = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  if (id.empty() || id.size() > 128) return false;
  if (!(letter(id[0]) || id[0] == '_')) return false;
  for (char c : id) {
    if (!(letter(c) || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

}  // namespace formica
