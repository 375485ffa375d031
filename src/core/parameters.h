// Parameter tables: every user-facing parameter struct declares its fields once — key, member,
// unit, valid range, one-line doc — and the scene reader, the command-line flags, JSON output,
// the viewer's panel and the key tables of docs/scenes.md are all driven by that one table.
// The default of a field is the struct's own member initialiser (one default per parameter):
// whoever needs it reads it from a default-constructed S. (The model: Jolt's ...Settings
// classes and Cytosim's property classes.)
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "core/error.h"
#include "core/vec3.h"

namespace tsg {

// The values a number may take: [min, max], either end open or unbounded (HUGE_VAL). Only
// finite numbers are ever inside: NaN and infinities are refused everywhere.
struct Range {
  double min = -HUGE_VAL, max = HUGE_VAL;
  bool min_open = false, max_open = false;

  bool contains(double v) const {
    return std::isfinite(v) && (min_open ? v > min : v >= min) && (max_open ? v < max : v <= max);
  }
  std::string text() const;  // "> 0", ">= 0", "in [0, 1)", "from 1 to 255", "finite"
  constexpr Range open_above() const { return {min, max, min_open, true}; }
};
inline constexpr Range any_finite{};  // every finite value
inline constexpr Range positive{0, HUGE_VAL, true, false};
inline constexpr Range non_negative{0, HUGE_VAL, false, false};
inline constexpr Range at_least_one{1, HUGE_VAL, false, false};
// A position or displacement: within 10^9 diameters of the origin. Every node is kept inside
// it (validate(System)), so that the float backends' cell arithmetic stays finite.
inline constexpr double max_coordinate = 1e9;
inline constexpr Range coordinate{-max_coordinate, max_coordinate, false, false};
constexpr Range from_to(double lo, double hi) { return {lo, hi, false, false}; }

using Size3 = std::array<std::uint32_t, 3>;  // counts along x, y, z
using Points = std::vector<Vec3d>;
using Indices = std::vector<std::int64_t>;  // negative ones count from the end (-1: the last)

template <class S>
using Member =
    std::variant<double S::*, std::uint32_t S::*, std::uint64_t S::*, int S::*, bool S::*,
                 Vec3d S::*, std::string S::*, Size3 S::*, Points S::*, Indices S::*>;

template <class S>
struct Field {
  Field(const char* key, Member<S> member, const char* unit, Range range, const char* doc,
        std::vector<std::string> choices = {}, bool required = false)
      : key(key),
        member(member),
        unit(unit),
        range(range),
        doc(doc),
        choices(std::move(choices)),
        required(required) {}

  const char* key;  // as in scene files and JSON; command-line flag --key (and --key-with-dashes)
  Member<S> member;
  const char* unit;                  // "" when dimensionless
  Range range;                       // numbers, and each component of a vector
  const char* doc;                   // one line
  std::vector<std::string> choices;  // strings: the values allowed (empty: any)
  bool required;                     // no default: a scene must give it
};

template <class S>
struct ParameterTable {
  const char* name;  // where the keys live in a scene file ("environment", "object: tensegrity")
  std::vector<Field<S>> fields;

  const Field<S>* find(std::string_view key) const {
    for (const Field<S>& f : fields)
      if (key == f.key) return &f;
    return nullptr;
  }
};

// The table of S: specialised next to each parameter struct (e.g. core/environment.cpp).
template <class S>
const ParameterTable<S>& parameters();

// GCC 12 instantiates every alternative of a Member and then warns that, say, a Vec3d cannot
// lie inside a 2-byte struct (-Warray-bounds), in branches that never run: the generic code
// that touches members is bracketed by these.
#define TSG_MEMBER_ACCESS_BEGIN \
  _Pragma("GCC diagnostic push") _Pragma("GCC diagnostic ignored \"-Warray-bounds\"")
#define TSG_MEMBER_ACCESS_END _Pragma("GCC diagnostic pop")

// Calls f with a reference to the field's member in s (double&, std::uint32_t&, ...).
template <class S, class F>
decltype(auto) with_member(const Field<S>& field, S& s, F&& f) {
  return std::visit([&](auto member) -> decltype(auto) { return f(s.*member); }, field.member);
}
template <class S, class F>
decltype(auto) with_member(const Field<S>& field, const S& s, F&& f) {
  return std::visit([&](auto member) -> decltype(auto) { return f(s.*member); }, field.member);
}

// The reason a value is outside its field's range, or "" when it is inside.
std::string out_of_range(const Range& range, const std::vector<std::string>& choices, double value);
template <class T>
requires(std::is_integral_v<T> && !std::is_same_v<T, bool>) std::string
    out_of_range(const Range& range, const std::vector<std::string>& choices, T value) {
  return out_of_range(range, choices, double(value));
}
std::string out_of_range(const Range& range, const std::vector<std::string>& choices,
                         const std::string& value);
std::string out_of_range(const Range& range, const std::vector<std::string>& choices, Vec3d value);
std::string out_of_range(const Range& range, const std::vector<std::string>& choices, Size3 value);
std::string out_of_range(const Range& range, const std::vector<std::string>& choices,
                         const Points& value);
inline std::string out_of_range(const Range&, const std::vector<std::string>&, bool) { return ""; }
inline std::string out_of_range(const Range&, const std::vector<std::string>&, const Indices&) {
  return "";
}

// The field's value as text, as a scene file writes it ("0.1", "true", "[0, 0, 0]", "\"cpu\"").
std::string value_text(double v);
std::string value_text(std::uint64_t v);
std::string value_text(int v);
std::string value_text(bool v);
std::string value_text(Vec3d v);
std::string value_text(const std::string& v);
std::string value_text(const Size3& v);
std::string value_text(const Points& v);
std::string value_text(const Indices& v);
inline std::string value_text(std::uint32_t v) { return value_text(std::uint64_t(v)); }

// "key = value" lines, one per field, as a scene file writes them.
TSG_MEMBER_ACCESS_BEGIN
template <class S>
std::string toml_lines(const S& s) {
  std::string out;
  for (const Field<S>& f : parameters<S>().fields)
    with_member(f, s, [&](const auto& v) {
      out.append(f.key).append(" = ").append(value_text(v)).append("\n");
    });
  return out;
}
TSG_MEMBER_ACCESS_END

// Throws ParameterError "<prefix><key> must be <range>, got <value>" for the first field of s
// outside its range.
TSG_MEMBER_ACCESS_BEGIN
template <class S>
void check_ranges(const S& s, const std::string& prefix = "") {
  for (const Field<S>& f : parameters<S>().fields) {
    with_member(f, s, [&](const auto& v) {
      const std::string why = out_of_range(f.range, f.choices, v);
      if (!why.empty())
        throw ParameterError(prefix + f.key + " must be " + why + ", got " + value_text(v));
    });
  }
}
TSG_MEMBER_ACCESS_END

}  // namespace tsg
