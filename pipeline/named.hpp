#pragma once
#include <string>
#include <vector>

#include "host/error.hpp"

namespace pastel {

// The entry of `table` whose .name is `name`; otherwise pastel::Error naming the known ones.
template <class Entry>
const Entry& find_named(const std::vector<Entry>& table, const std::string& name, const std::string& kind) {
  std::string known;
  for (const auto& entry : table) {
    if (entry.name == name) return entry;
    known += (known.empty() ? "" : ", ") + entry.name;
  }
  throw Error("unknown " + kind + " '" + name + "' (known: " + known + ")");
}

}  // namespace pastel
