#pragma once
/// \file
/// The default output directory of a command that writes several files (`fetire rig`,
/// `fetire fit`): `<prefix>-<tire name>` with every character of the name other than
/// letters, digits, '.', '-' and '_' replaced by '_' (runs of them by one, none at the end),
/// so that it is a plain name in the current directory whatever the tire file calls the tire.

#include <cctype>
#include <string>

namespace fetire::cli {

/// \param prefix "rig" or "fit"
/// \param tire_name the tire's `name` as the tire (or rig result) file gives it
inline std::string default_directory(const std::string& prefix, const std::string& tire_name) {
  std::string out = prefix + "-";
  for (const char ch : tire_name) {
    const bool kept = std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' || ch == '_';
    if (kept) out += ch;
    else if (out.back() != '_') out += '_';
  }
  while (out.size() > prefix.size() + 1 && out.back() == '_') out.pop_back();
  return out;
}

} // namespace fetire::cli
