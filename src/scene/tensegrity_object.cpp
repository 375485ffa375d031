// [[object]] type = "tensegrity": the thesis's filament (model/tensegrity.h), optionally
// calibrated to a flexural rigidity `ei` in N m^2 when the scene is built.
#include "measure/calibrate.h"
#include "model/centre_line.h"
#include "model/tensegrity.h"
#include "scene/key_docs.h"
#include "scene/object_types.h"

namespace tsg {

struct TensegrityTarget {
  double ei = 0;
};
template <>
const ParameterTable<TensegrityTarget>& parameters<TensegrityTarget>() {
  static const ParameterTable<TensegrityTarget> table{
      "object: tensegrity",
      {{"ei", &TensegrityTarget::ei, "N m^2", non_negative,
        "flexural rigidity to calibrate to instead of giving k_ap (0: none); the anchor distance "
        "too unless given, longer sections unless n_sections or section_length is given "
        "(overdamped dynamics: k_ap alone)"}}};
  return table;
}

namespace {

class TensegrityBuilder : public ObjectBuilder {
 public:
  TensegrityBuilder(const Table& t, const SceneContext& c)
      : t_(t), units_(c.units), overdamped_(c.overdamped) {
    read_fields(t, params_);
    // One k_pa for every set keeps the network's forces those of an energy (docs/model.md):
    // the overdamped dynamics' thermal fluctuations need it.
    if (overdamped_) params_ = overdamped_params(params_);
    t.checked([&] { validate(params_); });
    read_fields(t, target_);
    if (t.has("ei") && t.has("k_ap"))
      t.fail_key("ei", "give either ei or k_ap: ei sets k_ap by calibration");
  }

  void prepare(const SceneProgress& progress) override {
    if (!t_.has("ei")) return;
    CalibrateRequest q;
    q.start = params_;
    q.fix_anchor_distance = t_.has("anchor_distance");
    q.fix_length = t_.has("n_sections") || t_.has("section_length");
    q.ei_sim = target_.ei / units_.flexural_rigidity_si(1.0);
    if (progress) progress(t_.where + ": calibrating to EI = " + number(target_.ei) + " N m^2");
    try {
      params_ = (overdamped_ ? calibrate_overdamped(q.start, q.ei_sim) : calibrate(q)).params;
    } catch (const ParameterError& e) {
      t_.fail_key("ei", e.what());
    }
  }

  ObjectNodes build(System& s, const Pose& pose, std::uint32_t id) const override {
    return build_along(s, CentreLine::straight(pose.origin, pose.direction), id);
  }
  ObjectNodes build_along(System& s, const CentreLine& line, std::uint32_t id) const override {
    return add_tensegrity(s, params_, line, id);
  }
  bool follows_paths() const override { return true; }
  double length() const override { return tensegrity_length(params_); }
  double max_radius() const override { return params_.particle_radius; }
  bool has_anchor_sets() const override { return true; }
  TensegrityParams tensegrity() const override { return params_; }

 private:
  Table t_;
  Units units_;
  bool overdamped_;
  TensegrityParams params_;
  TensegrityTarget target_;
};

}  // namespace

ObjectType tensegrity_object_type() {
  return {"tensegrity",
          "the thesis's filament: particles held by springs to anchor sets",
          keys_of<TensegrityParams, TensegrityTarget>,
          {},
          [](const Table& t, const SceneContext& c) -> std::unique_ptr<ObjectBuilder> {
            return std::make_unique<TensegrityBuilder>(t, c);
          },
          key_rows<TensegrityParams, TensegrityTarget>};
}

}  // namespace tsg
