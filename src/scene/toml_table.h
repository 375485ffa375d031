// One table of a scene file as the reader sees it: typed values with errors that start with
// "file:line:column:" and name the key, unknown keys refused with the closest valid one, and
// the fields of a parameter table (core/parameters.h) read, type- and range-checked, in one call.
#pragma once

#include <toml++/toml.h>

#include <string>
#include <string_view>
#include <vector>

#include "core/parameters.h"
#include "scene/scene.h"

namespace tsg {

// Keys of a table that were valid once: the message says what to write instead.
struct RenamedKey {
  std::string_view key;
  std::string_view instead;  // "'grains' (the number of k-means grains)"
};

struct Table {
  const toml::table& t;
  std::string where;  // "object[2]", "environment", "" for the top level
  const std::string& file;

  [[noreturn]] void fail(const toml::source_region& at, const std::string& msg) const;
  [[noreturn]] void fail_key(std::string_view key, const std::string& msg) const;
  [[noreturn]] void fail_here(const std::string& msg) const;  // at the table itself
  std::string name(std::string_view key) const;

  // Refuses any key not in `keys`: a renamed one with its new name, another with the closest
  // valid key (or the list of them).
  void allow(const std::vector<std::string>& keys, const std::vector<RenamedKey>& renamed = {},
             const std::string& hint = "") const;

  bool has(std::string_view key) const { return t.contains(key); }
  void require(std::string_view key) const;  // "[where] needs 'key'"
  Table sub(std::string_view key) const;
  std::vector<Table> array_of_tables(std::string_view key) const;

  // Each reads the value of `key` into `out` when the key is present; wrong types are refused.
  void read(std::string_view key, double& out) const;
  void read(std::string_view key, std::uint64_t& out) const;
  void read(std::string_view key, std::uint32_t& out) const;
  void read(std::string_view key, int& out) const;
  void read(std::string_view key, bool& out) const;
  void read(std::string_view key, std::string& out) const;
  void read(std::string_view key, Vec3d& out) const;
  void read(std::string_view key, Size3& out) const;
  void read(std::string_view key, Points& out) const;
  void read(std::string_view key, Indices& out) const;

  // Runs a check written in the engine (validate(...)); the parameter its message names is
  // looked up here to point at its line.
  template <class F>
  void checked(F&& f) const {
    try {
      f();
    } catch (const SceneError&) {
      throw;
    } catch (const ParameterError& e) {
      fail_parameter(e.what());
    }
  }
  [[noreturn]] void fail_parameter(const std::string& msg) const;

 private:
  Vec3d vec(const toml::node& n, const std::string& what) const;
};

// The keys of the parameter tables of S... .
template <class... S>
std::vector<std::string> keys_of() {
  std::vector<std::string> keys;
  (..., [&] {
    for (const Field<S>& f : parameters<S>().fields) keys.push_back(f.key);
  }());
  return keys;
}

TSG_MEMBER_ACCESS_BEGIN
// Reads every field of S's table that `t` has into `s`, each checked against its range, and
// refuses a missing required one.
template <class S>
void read_fields(const Table& t, S& s) {
  for (const Field<S>& f : parameters<S>().fields) {
    if (!t.has(f.key)) {
      if (f.required) t.require(f.key);
      continue;
    }
    with_member(f, s, [&](auto& value) {
      t.read(f.key, value);
      const std::string why = out_of_range(f.range, f.choices, value);
      if (!why.empty()) t.fail_key(f.key, "must be " + why + ", got " + value_text(value));
    });
  }
}
TSG_MEMBER_ACCESS_END

}  // namespace tsg
