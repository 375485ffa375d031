// The object types a scene's [[object]] may name (tensegrity, spring_compound, molecule, and
// the next ones): each declares its keys through its parameter tables, reads them (parsing
// only) and builds copies when the scene is built. docs/architecture.md: how to add one.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "model/object.h"
#include "model/placement.h"
#include "scene/toml_table.h"

namespace tsg {

class CentreLine;

// What a scene reader knows when it reads an object.
struct SceneContext {
  std::string file;  // the scene file (relative paths start from its folder)
  Units units;
  bool overdamped = false;  // the scene's dynamics (calibration has no stability limit then)
};

// One [[object]]'s own part, read from its type's keys and built when the scene is built.
class ObjectBuilder {
 public:
  virtual ~ObjectBuilder() = default;
  // The heavy work (calibration, reading a molecule, k-means), once, before the first copy;
  // `progress` is told what runs. Errors name the object's keys (SceneError).
  virtual void prepare(const SceneProgress& progress) { (void)progress; }
  virtual ObjectNodes build(System& s, const Pose& pose, std::uint32_t id) const = 0;
  // Along a path; only types that follow paths (tensegrity) override it.
  virtual ObjectNodes build_along(System& s, const CentreLine& line, std::uint32_t id) const;
  virtual bool follows_paths() const { return false; }
  virtual double length() const = 0;      // along the axis, for random placement
  virtual double max_radius() const = 0;  // of its particles
  virtual bool has_anchor_sets() const { return false; }
  virtual bool has_own_b_factors() const { return false; }    // molecules: their atoms'
  virtual TensegrityParams tensegrity() const { return {}; }  // what a tensegrity was built from
};

struct ObjectType {
  std::string name;
  std::string doc;
  std::function<std::vector<std::string>()> keys;  // its own, from its tables
  std::vector<RenamedKey> renamed;                 // keys it had before, and what to write instead
  std::function<std::unique_ptr<ObjectBuilder>(const Table&, const SceneContext&)> read;
  std::function<std::string()> key_docs;  // the rows of its key table (docs/scenes.md)
};

const std::vector<ObjectType>& object_types();
const ObjectType* find_object_type(const std::string& name);

// The registry's entries, one file each.
ObjectType tensegrity_object_type();
ObjectType spring_compound_object_type();
ObjectType molecule_object_type();

}  // namespace tsg
