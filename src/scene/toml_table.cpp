#include "scene/toml_table.h"

#include <algorithm>
#include <cmath>

namespace tsg {
namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string type_of(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "a whole number";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date or time";
  }
}

// A key as a message may quote it: long ones are cut (a mutated file may hold megabytes).
std::string quoted(std::string_view key) {
  return key.size() <= 64 ? std::string(key) : std::string(key.substr(0, 61)) + "...";
}

}  // namespace

void Table::fail(const toml::source_region& at, const std::string& msg) const {
  throw SceneError(file + ":" + std::to_string(at.begin.line) + ":" +
                   std::to_string(at.begin.column) + ": " + msg);
}

void Table::fail_key(std::string_view key, const std::string& msg) const {
  const toml::node* n = t.get(key);
  fail(n ? n->source() : t.source(), name(key) + ": " + msg);
}

void Table::fail_here(const std::string& msg) const {
  fail(t.source(), std::string(1, '[').append(where).append("] ").append(msg));
}

std::string Table::name(std::string_view key) const {
  return where.empty() ? std::string(key) : where + "." + std::string(key);
}

void Table::allow(const std::vector<std::string>& keys, const std::vector<RenamedKey>& renamed,
                  const std::string& hint) const {
  for (auto&& [k, v] : t) {
    const std::string_view key = k.str();
    if (std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
    for (const RenamedKey& r : renamed)
      if (r.key == key)
        fail(k.source(), std::string(1, '\'')
                             .append(key)
                             .append("' in [")
                             .append(where)
                             .append("] is now ")
                             .append(r.instead));
    std::string msg = std::string("unknown key '").append(quoted(key)).append("' in [");
    msg.append(where).append("]").append(hint);
    std::string_view best;
    std::size_t best_d = 99;
    for (const std::string& c : keys)
      if (const std::size_t d = edit_distance(key.substr(0, 100), c); d < best_d)
        best_d = d, best = c;
    if (best_d <= std::max<std::size_t>(2, key.size() / 3)) {
      msg.append(" (did you mean '").append(best).append("'?)");
    } else {
      msg += "; valid keys:";
      for (const std::string& c : keys) msg.append(" ").append(c);
    }
    fail(k.source(), msg);
  }
}

void Table::require(std::string_view key) const {
  if (!has(key)) fail_here("needs '" + std::string(key) + "'");
}

Table Table::sub(std::string_view key) const {
  const toml::node* n = t.get(key);
  if (!n->is_table()) fail_key(key, "must be a table");
  return {*n->as_table(), name(key), file};
}

std::vector<Table> Table::array_of_tables(std::string_view key) const {
  std::vector<Table> out;
  const toml::node* n = t.get(key);
  if (!n) return out;
  const toml::array* a = n->as_array();
  const std::string written = where.empty() ? std::string(key) : name(key);
  if (!a) fail_key(key, "must be written as [[" + written + "]] tables");
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    const std::string here = written + "[" + std::to_string(i) + "]";
    if (!e.is_table()) fail(e.source(), here + " must be a table");
    out.push_back({*e.as_table(), here, file});
  }
  return out;
}

void Table::read(std::string_view key, double& out) const {
  const toml::node* n = t.get(key);
  if (!n) return;
  if (n->is_integer()) {
    out = double(n->as_integer()->get());
  } else if (n->is_floating_point()) {
    out = n->as_floating_point()->get();
  } else {
    fail_key(key, "must be a number, got " + type_of(*n));
  }
}

void Table::read(std::string_view key, std::uint64_t& out) const {
  const toml::node* n = t.get(key);
  if (!n) return;
  if (!n->is_integer()) fail_key(key, "must be a whole number, got " + type_of(*n));
  const std::int64_t v = n->as_integer()->get();
  if (v < 0) fail_key(key, "must be >= 0, got " + std::to_string(v));
  out = std::uint64_t(v);
}

void Table::read(std::string_view key, std::uint32_t& out) const {
  std::uint64_t v = out;
  read(key, v);
  if (v > 0xFFFFFFFFull) fail_key(key, "is too large: " + std::to_string(v));
  out = std::uint32_t(v);
}

void Table::read(std::string_view key, int& out) const {
  const toml::node* n = t.get(key);
  if (!n) return;
  if (!n->is_integer()) fail_key(key, "must be a whole number, got " + type_of(*n));
  const std::int64_t v = n->as_integer()->get();
  if (v < -0x7FFFFFFF || v > 0x7FFFFFFF) fail_key(key, "is too large: " + std::to_string(v));
  out = int(v);
}

void Table::read(std::string_view key, bool& out) const {
  const toml::node* n = t.get(key);
  if (!n) return;
  if (!n->is_boolean()) fail_key(key, "must be true or false, got " + type_of(*n));
  out = n->as_boolean()->get();
}

void Table::read(std::string_view key, std::string& out) const {
  const toml::node* n = t.get(key);
  if (!n) return;
  if (!n->is_string()) fail_key(key, "must be a string, got " + type_of(*n));
  out = n->as_string()->get();
}

Vec3d Table::vec(const toml::node& n, const std::string& what) const {
  const toml::array* a = n.as_array();
  if (!a || a->size() != 3)
    fail(n.source(), what + " must be an array of 3 numbers, like [0, 1, 0]");
  double c[3];
  for (std::size_t i = 0; i < 3; ++i) {
    const toml::node& e = *a->get(i);
    if (e.is_integer()) {
      c[i] = double(e.as_integer()->get());
    } else if (e.is_floating_point()) {
      c[i] = e.as_floating_point()->get();
    } else {
      fail(e.source(), what + " must be an array of 3 numbers, got " + type_of(e));
    }
    if (!std::isfinite(c[i])) fail(e.source(), what + " must be finite");
  }
  return {c[0], c[1], c[2]};
}

void Table::read(std::string_view key, Vec3d& out) const {
  if (const toml::node* n = t.get(key)) out = vec(*n, name(key));
}

void Table::read(std::string_view key, Size3& out) const {
  const toml::node* n = t.get(key);
  if (!n) return;
  const toml::array* a = n->as_array();
  if (!a || a->size() != 3) fail_key(key, "must be an array of 3 whole numbers, like [4, 4, 1]");
  for (std::size_t i = 0; i < 3; ++i) {
    const toml::node& e = *a->get(i);
    if (!e.is_integer() || e.as_integer()->get() < 1 || e.as_integer()->get() > 1000000)
      fail(e.source(), name(key) + " must hold whole numbers from 1 to 1000000");
    out[i] = std::uint32_t(e.as_integer()->get());
  }
}

void Table::read(std::string_view key, Points& out) const {
  const toml::node* n = t.get(key);
  if (!n) return;
  const toml::array* a = n->as_array();
  if (!a) fail_key(key, "must be an array of points, like [[0, 0, 0], [10, 0, 0]]");
  out.clear();
  for (std::size_t i = 0; i < a->size(); ++i)
    out.push_back(vec(*a->get(i), name(key) + "[" + std::to_string(i) + "]"));
}

void Table::read(std::string_view key, Indices& out) const {
  const toml::node* n = t.get(key);
  if (!n) return;
  const toml::array* a = n->as_array();
  if (!a) fail_key(key, "must be an array of whole numbers, like [0] or [0, -1]");
  out.clear();
  for (std::size_t i = 0; i < a->size(); ++i) {
    if (!a->get(i)->is_integer()) fail(a->get(i)->source(), name(key) + " must hold whole numbers");
    out.push_back(a->get(i)->as_integer()->get());
  }
}

void Table::fail_parameter(const std::string& msg) const {
  for (auto&& [k, v] : t)
    if (msg.find(std::string(1, ' ').append(k.str()).append(" ")) != std::string::npos ||
        msg.find(std::string(k.str()).append(" must")) != std::string::npos)
      fail(v.source(), std::string(1, '[').append(where).append("] ").append(msg));
  fail_here(msg);
}

}  // namespace tsg
