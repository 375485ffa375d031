#include "backends/lammps/spring_types.h"

#include <algorithm>
#include <map>
#include <optional>
#include <tuple>

#include "core/error.h"

namespace tsg::lammps {
namespace {

using Key = std::tuple<double, double, double>;

Key key(const SpringClass& c) { return {c.rest, c.k_low, c.k_high}; }

}  // namespace

SpringClass spring_class(const Spring& s) {
  return s.a < s.b ? SpringClass{s.rest, s.k_a, s.k_b} : SpringClass{s.rest, s.k_b, s.k_a};
}

Spring spring_of(std::uint32_t a, std::uint32_t b, const SpringClass& c) {
  return a < b ? Spring{a, b, c.rest, c.k_low, c.k_high} : Spring{a, b, c.rest, c.k_high, c.k_low};
}

SpringTypes::SpringTypes(const std::vector<Spring>& springs) {
  std::map<Key, std::int32_t> by_key;
  type_.reserve(springs.size());
  ends_.reserve(2 * springs.size());
  for (const Spring& s : springs) {
    ends_.insert(ends_.end(), {s.a, s.b});
    const SpringClass c = spring_class(s);
    const auto [it, added] = by_key.try_emplace(key(c), std::int32_t(classes_.size()) + 1);
    if (added) classes_.push_back(c);
    type_.push_back(it->second);
  }
  used_ = classes_.size();
  const std::size_t capacity = std::min(springs.size(), used_ + std::max<std::size_t>(used_, 4096));
  classes_.resize(std::max(capacity, used_));
}

SpringTypesUpdate SpringTypes::update(const std::vector<Spring>& springs) {
  if (springs.size() != type_.size())
    throw ParameterError("lammps backend: " + std::to_string(springs.size()) +
                         " springs given, the system has " + std::to_string(type_.size()));
  // A type keeps its constants where one of its springs keeps them, else takes the new ones of
  // its first spring (a change of every spring of a type alike: no retype); the springs that
  // then differ from their type go to one of their constants, existing or not used yet.
  std::vector<SpringClass> classes = classes_;
  std::vector<std::uint8_t> settled(used_, 0);
  for (std::size_t s = 0; s < springs.size(); ++s) {
    const auto t = std::size_t(type_[s] - 1);
    if (key(spring_class(springs[s])) == key(classes_[t])) settled[t] = 1;
  }
  for (std::size_t s = 0; s < springs.size(); ++s) {
    const auto t = std::size_t(type_[s] - 1);
    if (!settled[t]) classes[t] = spring_class(springs[s]), settled[t] = 1;
  }
  std::map<Key, std::int32_t> by_key;
  for (std::size_t t = 0; t < used_; ++t) by_key.try_emplace(key(classes[t]), std::int32_t(t) + 1);
  std::size_t used = used_;
  SpringTypesUpdate u;
  std::vector<std::int32_t> type = type_;
  for (std::size_t s = 0; s < springs.size(); ++s) {
    const SpringClass c = spring_class(springs[s]);
    if (key(c) == key(classes[std::size_t(type[s] - 1)])) continue;
    auto it = by_key.find(key(c));
    if (it == by_key.end()) {
      if (used == classes.size())
        throw ParameterError(
            "lammps backend: the springs' new rest lengths and constants need more than the " +
            std::to_string(classes.size()) +
            " bond types declared when the system was loaded; load it again");
      classes[used] = c;
      it = by_key.emplace(key(c), std::int32_t(++used)).first;
    }
    const Spring& sp = springs[s];
    u.retypes.push_back(
        {std::uint32_t(s), std::min(sp.a, sp.b), std::max(sp.a, sp.b), type[s], it->second});
    type[s] = it->second;
  }
  classes_ = classes;
  type_ = std::move(type);
  used_ = used;
  u.classes = classes_;
  return u;
}

}  // namespace tsg::lammps
