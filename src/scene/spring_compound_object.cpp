// [[object]] type = "spring_compound": the thesis's baseline, a lattice of particles joined to
// every neighbour within a cut-off (model/spring_compound.h).
#include "model/centre_line.h"
#include "model/spring_compound.h"
#include "scene/key_docs.h"
#include "scene/object_types.h"

namespace tsg {
namespace {

// Maps the object's own frame (x along `direction`) to the scene.
Vec3d to_scene(const Pose& pose, Vec3d local) {
  const Frame f = CentreLine::straight(pose.origin, pose.direction).frames({0})[0];
  return pose.origin + f.tangent * local.x + f.normal * local.y + f.binormal * local.z;
}

class SpringCompoundBuilder : public ObjectBuilder {
 public:
  explicit SpringCompoundBuilder(const Table& t) {
    read_fields(t, p_);
    if (p_.cutoff == 0) p_.cutoff = 1.5 * p_.spacing;
    points_ = lattice_points(p_.size, p_.spacing);
  }
  ObjectNodes build(System& s, const Pose& pose, std::uint32_t id) const override {
    std::vector<Vec3d> pts;
    for (const Vec3d& p : points_) pts.push_back(to_scene(pose, p));
    return add_spring_compound(s, pts, p_.cutoff, p_.k_spring, p_.radius, id);
  }
  double length() const override { return (p_.size[0] - 1) * p_.spacing; }
  double max_radius() const override { return p_.radius; }

 private:
  SpringCompoundParams p_;
  std::vector<Vec3d> points_;  // own frame
};

}  // namespace

ObjectType spring_compound_object_type() {
  return {"spring_compound",
          "the baseline: a lattice of particles, springs to every neighbour within a cut-off",
          keys_of<SpringCompoundParams>,
          {{"k", "'k_spring' (the spring constant)"}},
          [](const Table& t, const SceneContext&) -> std::unique_ptr<ObjectBuilder> {
            return std::make_unique<SpringCompoundBuilder>(t);
          },
          key_rows<SpringCompoundParams>};
}

}  // namespace tsg
