// The key tables of docs/scenes.md, generated from the parameter tables (a test compares them
// with the document; `tsg keys` prints them).
#pragma once

#include <memory>
#include <string>
#include <type_traits>

#include "core/parameters.h"

namespace tsg {

TSG_MEMBER_ACCESS_BEGIN
// "| `key` | unit | valid | default | meaning |" for each field of S.
template <class S>
std::string key_rows_of() {
  std::string out;
  const S defaults{};
  for (const Field<S>& f : parameters<S>().fields) {
    std::string valid, fallback;
    with_member(f, defaults, [&](const auto& v) {
      using T = std::decay_t<decltype(v)>;
      fallback = f.required ? "required" : value_text(v);
      if constexpr (std::is_same_v<T, bool>) {
        valid = "true, false";
      } else if constexpr (std::is_same_v<T, std::string>) {
        for (const std::string& c : f.choices) valid += (valid.empty() ? "" : ", ") + c;
        if (valid.empty()) valid = "text";
      } else if constexpr (std::is_same_v<T, Indices>) {
        valid = "indices";
      } else {
        valid = f.range.text();
      }
    });
    out += "| `" + std::string(f.key) + "` | " + f.unit + " | " + valid + " | `" + fallback +
           "` | " + f.doc + " |\n";
  }
  return out;
}
TSG_MEMBER_ACCESS_END

// The rows of the tables of S..., one after the other.
template <class... S>
std::string key_rows() {
  return (std::string() + ... + key_rows_of<S>());
}

// Every table of a scene file, in the order docs/scenes.md gives them.
std::string scene_key_tables();

}  // namespace tsg
