// The springs as LAMMPS bond types: one type per distinct rest length and pair of constants, so
// that a rank keeps a table of the system's kinds of spring (a few per tensegrity object kind),
// not one entry per spring. A spring's constants are named by its ends' node ids: k_low at the
// end with the lower id, k_high at the other (LAMMPS's bond lists name a bond's ends in no fixed
// order, its atom ids tell them apart). Rank 0 keeps each spring's type; a live change of rest
// lengths or constants rewrites a type's entry in place where every spring of the type changed
// alike, and moves the others to a type of their new constants (a retype, sent to the ranks).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "core/system.h"

namespace tsg::lammps {

struct SpringClass {
  double rest = 0, k_low = 0, k_high = 0;
};

SpringClass spring_class(const Spring& s);
// The spring between nodes a and b of a class (its inverse; roles generic).
Spring spring_of(std::uint32_t a, std::uint32_t b, const SpringClass& c);

// A spring whose bond type changes: its index, its ends' node ids (low < high) and its types.
struct Retype {
  std::uint32_t spring = 0, low = 0, high = 0;
  std::int32_t from = 0, to = 0;  // bond types (1-based)
};

struct SpringTypesUpdate {
  std::vector<SpringClass> classes;  // the whole table, per bond type - 1
  std::vector<Retype> retypes;       // in spring order
  double ghost_cutoff = 0;           // a longer one that longer springs need (0: it stays)
};

class SpringTypes {
 public:
  // The types of a system's springs, and room for new kinds of spring made by live changes:
  // as many types again as there are at load (at least 4096), never more than the springs.
  explicit SpringTypes(const std::vector<Spring>& springs);

  const std::vector<SpringClass>& classes() const { return classes_; }  // `capacity` entries
  std::size_t size() const { return type_.size(); }
  std::int32_t type_of(std::size_t spring) const { return type_[spring]; }
  // A spring's ends, as given: what the overdamped step needs beside its type (12 bytes a
  // spring instead of a copy of the springs).
  std::pair<std::uint32_t, std::uint32_t> ends(std::size_t spring) const {
    return {ends_[2 * spring], ends_[2 * spring + 1]};
  }

  // The same springs with new rest lengths or constants; throws ParameterError (and changes
  // nothing) where they need more types than were declared at load.
  SpringTypesUpdate update(const std::vector<Spring>& springs);

 private:
  std::vector<SpringClass> classes_;
  std::vector<std::int32_t> type_;   // per spring, 1-based
  std::vector<std::uint32_t> ends_;  // per spring: a, b
  std::size_t used_ = 0;             // types 1 .. used_ hold springs
};

}  // namespace tsg::lammps
