#include "scene/scene.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include "model/centre_line.h"
#include "model/joint.h"
#include "model/placement.h"
#include "model/spring_compound.h"
#include "model/tensegrity.h"
#include "measure/calibrate.h"
#include "molecule/molecule_model.h"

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

// One table of the file being read, with the name it has in messages ("object[2]").
struct Table {
  const toml::table& t;
  std::string where;
  const std::string& file;

  [[noreturn]] void fail(const toml::source_region& at, const std::string& msg) const {
    throw SceneError(file + ":" + std::to_string(at.begin.line) + ":" +
                     std::to_string(at.begin.column) + ": " + msg);
  }
  [[noreturn]] void fail_key(std::string_view key, const std::string& msg) const {
    const toml::node* n = t.get(key);
    fail(n ? n->source() : t.source(), name(key) + ": " + msg);
  }
  std::string name(std::string_view key) const {
    return where.empty() ? std::string(key) : where + "." + std::string(key);
  }

  void allow(std::initializer_list<std::string_view> keys) const {
    for (auto&& [k, v] : t) {
      if (std::find(keys.begin(), keys.end(), k.str()) != keys.end()) continue;
      std::string_view best;
      std::size_t best_d = 99;
      for (std::string_view c : keys)
        if (const std::size_t d = edit_distance(k.str(), c); d < best_d) best_d = d, best = c;
      std::string msg = "unknown key '";
      msg.append(k.str()).append("' in [").append(where).append("]");
      if (best_d <= std::max<std::size_t>(2, k.str().size() / 3))
        msg.append(" (did you mean '").append(best).append("'?)");
      else {
        msg += "; valid keys:";
        for (std::string_view c : keys) msg.append(" ").append(c);
      }
      fail(k.source(), msg);
    }
  }

  bool has(std::string_view key) const { return t.contains(key); }

  double number(std::string_view key, double fallback) const {
    const toml::node* n = t.get(key);
    if (!n) return fallback;
    if (n->is_integer()) return double(n->as_integer()->get());
    if (!n->is_floating_point()) fail_key(key, "must be a number, got " + type_of(*n));
    return n->as_floating_point()->get();
  }
  double required_number(std::string_view key) const {
    if (!has(key)) fail(t.source(), "[" + where + "] needs '" + std::string(key) + "'");
    return number(key, 0);
  }
  std::uint64_t count(std::string_view key, std::uint64_t fallback) const {
    const toml::node* n = t.get(key);
    if (!n) return fallback;
    if (!n->is_integer()) fail_key(key, "must be a whole number, got " + type_of(*n));
    const std::int64_t v = n->as_integer()->get();
    if (v < 0) fail_key(key, "must be >= 0, got " + std::to_string(v));
    return std::uint64_t(v);
  }
  std::uint32_t count32(std::string_view key, std::uint32_t fallback) const {
    const std::uint64_t v = count(key, fallback);
    if (v > 0xFFFFFFFFull) fail_key(key, "is too large: " + std::to_string(v));
    return std::uint32_t(v);
  }
  bool boolean(std::string_view key, bool fallback) const {
    const toml::node* n = t.get(key);
    if (!n) return fallback;
    if (!n->is_boolean()) fail_key(key, "must be true or false, got " + type_of(*n));
    return n->as_boolean()->get();
  }
  std::string string(std::string_view key, const std::string& fallback) const {
    const toml::node* n = t.get(key);
    if (!n) return fallback;
    if (!n->is_string()) fail_key(key, "must be a string, got " + type_of(*n));
    return n->as_string()->get();
  }
  std::string choice(std::string_view key, const std::string& fallback,
                     std::initializer_list<std::string_view> options) const {
    const std::string v = string(key, fallback);
    if (std::find(options.begin(), options.end(), v) != options.end()) return v;
    std::string list;
    for (std::string_view o : options) list += (list.empty() ? "" : ", ") + std::string(o);
    fail_key(key, "must be one of " + list + "; got '" + v + "'");
  }
  Vec3d vec(const toml::node& n, const std::string& what) const {
    const toml::array* a = n.as_array();
    if (!a || a->size() != 3)
      fail(n.source(), what + " must be an array of 3 numbers, like [0, 1, 0]");
    double c[3];
    for (std::size_t i = 0; i < 3; ++i) {
      const toml::node& e = *a->get(i);
      if (e.is_integer()) c[i] = double(e.as_integer()->get());
      else if (e.is_floating_point()) c[i] = e.as_floating_point()->get();
      else fail(e.source(), what + " must be an array of 3 numbers, got " + type_of(e));
      if (!std::isfinite(c[i])) fail(e.source(), what + " must be finite");
    }
    return {c[0], c[1], c[2]};
  }
  Vec3d vec(std::string_view key, Vec3d fallback) const {
    const toml::node* n = t.get(key);
    return n ? vec(*n, name(key)) : fallback;
  }
  std::vector<Vec3d> points(std::string_view key) const {
    const toml::array* a = t.get(key) ? t.get(key)->as_array() : nullptr;
    if (!a) fail_key(key, "must be an array of points, like [[0, 0, 0], [10, 0, 0]]");
    std::vector<Vec3d> out;
    for (std::size_t i = 0; i < a->size(); ++i)
      out.push_back(vec(*a->get(i), name(key) + "[" + std::to_string(i) + "]"));
    return out;
  }
  std::array<std::uint32_t, 3> size3(std::string_view key, std::array<std::uint32_t, 3> fb) const {
    const toml::node* n = t.get(key);
    if (!n) return fb;
    const toml::array* a = n->as_array();
    if (!a || a->size() != 3)
      fail_key(key, "must be an array of 3 whole numbers, like [4, 4, 1]");
    std::array<std::uint32_t, 3> out{};
    for (std::size_t i = 0; i < 3; ++i) {
      const toml::node& e = *a->get(i);
      if (!e.is_integer() || e.as_integer()->get() < 1 || e.as_integer()->get() > 1000000)
        fail(e.source(), name(key) + " must hold whole numbers from 1 to 1000000");
      out[i] = std::uint32_t(e.as_integer()->get());
    }
    return out;
  }
  Table sub(std::string_view key) const {
    const toml::node* n = t.get(key);
    if (!n->is_table()) fail_key(key, "must be a table");
    return {*n->as_table(), where.empty() ? std::string(key) : name(key), file};
  }

  // Runs a check written in the engine (validate(...)); its message names a parameter, which
  // is looked up here to point at its line.
  template <class F>
  void checked(F&& f) const {
    try {
      f();
    } catch (const SceneError&) {
      throw;
    } catch (const ParameterError& e) {
      const std::string msg = e.what();
      for (auto&& [k, v] : t)
        if (msg.find(" " + std::string(k.str()) + " ") != std::string::npos ||
            msg.find(std::string(k.str()) + " must") != std::string::npos)
          fail(v.source(), "[" + where + "] " + msg);
      fail(t.source(), "[" + where + "] " + msg);
    }
  }

  static std::string type_of(const toml::node& n) {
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
};

// The tables of an array of tables such as [[object]].
std::vector<Table> tables(const toml::table& root, std::string_view key, const std::string& file) {
  std::vector<Table> out;
  const toml::node* n = root.get(key);
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) {
    Table{root, "", file}.fail(n->source(), "'" + std::string(key) + "' must be written as [[" +
                                                std::string(key) + "]] tables");
  }
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    if (!e.is_table())
      Table{root, "", file}.fail(e.source(), std::string(key) + "[" + std::to_string(i) +
                                                 "] must be a table");
    out.push_back({*e.as_table(), std::string(key) + "[" + std::to_string(i) + "]", file});
  }
  return out;
}

Units read_units(const Table& t) {
  t.allow({"preset", "diameter_m", "mass_kg", "cycle_s"});
  const std::string preset =
      t.choice("preset", "simulation", {"simulation", "microtubule", "molecule"});
  Units u = preset == "microtubule" ? microtubule_units()
            : preset == "molecule"  ? molecule_units()
                                    : Units{};
  if (t.has("diameter_m") || t.has("mass_kg") || t.has("cycle_s")) u.name = "user";
  if (t.has("cycle_s")) u.real_time = true;
  u.diameter_m = t.number("diameter_m", u.diameter_m);
  u.mass_kg = t.number("mass_kg", u.mass_kg);
  u.cycle_s = t.number("cycle_s", u.cycle_s);
  t.checked([&] { validate(u); });
  return u;
}

Environment read_environment(const Table& t) {
  t.allow({"drag", "gravity", "collision_strength", "contact_force_cap", "temperature", "seed",
           "exclude_bonded_contacts"});
  Environment e;
  e.drag = t.number("drag", e.drag);
  e.gravity = t.vec("gravity", e.gravity);
  e.collision_strength = t.number("collision_strength", e.collision_strength);
  e.contact_force_cap = t.number("contact_force_cap", e.contact_force_cap);
  e.temperature = t.number("temperature", e.temperature);
  e.seed = t.count("seed", e.seed);
  e.exclude_bonded_contacts = t.boolean("exclude_bonded_contacts", true);
  t.checked([&] { validate(e); });
  return e;
}

TensegrityParams read_tensegrity(const Table& t, const Units& units) {
  TensegrityParams p;
  p.k_pp = t.number("k_pp", p.k_pp);
  p.k_aa = t.number("k_aa", p.k_aa);
  p.k_ap = t.number("k_ap", p.k_ap);
  p.anchor_distance = t.number("anchor_distance", p.anchor_distance);
  p.n_sections = t.count32("n_sections", p.n_sections);
  p.section_length = t.count32("section_length", p.section_length);
  p.bridge = t.count32("bridge", p.bridge);
  p.particle_radius = t.number("radius", p.particle_radius);
  p.twist_brace = t.boolean("twist_brace", p.twist_brace);
  p.bridge_all_corners = t.boolean("bridge_all_corners", p.bridge_all_corners);
  t.checked([&] { validate(p); });
  if (t.has("ei")) {  // a flexural rigidity in N m^2: k_ap (and the anchor distance) calibrated
    if (t.has("k_ap"))
      t.fail_key("ei", "give either ei or k_ap: ei sets k_ap by calibration");
    CalibrateRequest q;
    q.start = p;
    q.fix_anchor_distance = t.has("anchor_distance");
    q.fix_length = t.has("n_sections") || t.has("section_length");
    q.ei_sim = t.number("ei", 0) / units.flexural_rigidity_si(1.0);
    try {
      p = calibrate(q).params;
    } catch (const ParameterError& e) {
      t.fail_key("ei", e.what());
    }
  }
  return p;
}

CentreLine read_line(const Table& t) {
  if (t.has("path")) return CentreLine::path(t.points("path"), t.boolean("smooth", false));
  return CentreLine::straight(t.vec("origin", {}), t.vec("direction", {1, 0, 0}));
}

// Maps the object's own frame (x along `direction`) to the scene.
Vec3d to_scene(const Pose& pose, Vec3d local) {
  const Frame f = CentreLine::straight(pose.origin, pose.direction).frames({0})[0];
  return pose.origin + f.tangent * local.x + f.normal * local.y + f.binormal * local.z;
}

struct Builder {
  std::string type;
  TensegrityParams tensegrity;
  std::vector<Vec3d> compound_points;  // own frame
  double cutoff = 1.5, k = 0.1, radius = 0.5;
  double length = 0;  // extent along the axis, for random placement
  // molecules: read once, built centred on each pose's origin (their own orientation)
  std::shared_ptr<const Molecule> molecule;
  bool coarse = false;
  AtomicModelParams atomic;
  CoarseParams coarse_params;
  std::shared_ptr<const CoarseModel> coarse_model;

  ObjectNodes at(System& s, const CentreLine& line, std::uint32_t id) const {
    return add_tensegrity(s, tensegrity, line, id);
  }
  ObjectNodes at(System& s, const Pose& pose, std::uint32_t id) const {
    if (type == "tensegrity") return at(s, CentreLine::straight(pose.origin, pose.direction), id);
    if (type == "molecule")
      return coarse ? add_coarse_model(s, *coarse_model, coarse_params, pose.origin, id)
                    : add_atomic_model(s, *molecule, atomic, pose.origin, id);
    std::vector<Vec3d> pts;
    for (const Vec3d& p : compound_points) pts.push_back(to_scene(pose, p));
    return add_spring_compound(s, pts, cutoff, k, radius, id);
  }
};

std::vector<double> rest_lengths(const System& s, const ObjectNodes& obj) {
  std::vector<double> out;
  for (std::size_t i = 0; i < obj.spring_count; ++i) out.push_back(s.springs[obj.first_spring + i].rest);
  return out;
}

class SceneReader {
 public:
  explicit SceneReader(std::string file) : file_(std::move(file)) {}

  Scene read(const toml::table& root) {
    Table top{root, "", file_};
    top.allow({"units", "environment", "run", "output", "object", "joint", "trigger", "trap",
               "hands", "haptics"});
    Scene s;
    s.file = file_;
    if (top.has("units")) s.units = read_units(top.sub("units"));
    units_ = s.units;
    if (top.has("environment")) s.environment = read_environment(top.sub("environment"));
    if (top.has("run")) {
      const Table run = top.sub("run");
      run.allow({"cycles", "backend", "threads"});
      s.cycles = run.count("cycles", s.cycles);
      s.backend = run.string("backend", s.backend);
      s.threads = int(run.count32("threads", 0));
    }
    if (top.has("output")) {
      const Table out = top.sub("output");
      out.allow({"trajectory", "trajectory_every", "observables", "observables_every"});
      s.output.trajectory = out.string("trajectory", "");
      s.output.observables = out.string("observables", "");
      s.output.trajectory_every = out.count("trajectory_every", s.output.trajectory_every);
      s.output.observables_every = out.count("observables_every", s.output.observables_every);
      if (s.output.trajectory_every == 0) out.fail_key("trajectory_every", "must be >= 1");
      if (s.output.observables_every == 0) out.fail_key("observables_every", "must be >= 1");
    }
    if (top.has("hands")) read_hands(top.sub("hands"), s.hands);
    if (top.has("haptics")) read_haptics(top.sub("haptics"), s.hands);
    const std::vector<Table> objects = tables(root, "object", file_);
    if (objects.empty())
      top.fail(root.source(), "the scene has no objects; add an [[object]] table");
    for (const Table& t : objects) read_object(t, s);
    for (const Table& t : tables(root, "joint", file_)) read_joint(t, s);
    for (const Table& t : tables(root, "trigger", file_)) read_trigger(t, s);
    for (const Table& t : tables(root, "trap", file_)) read_trap(t, s);
    std::stable_sort(s.triggers.begin(), s.triggers.end(),
                     [](const ShapeTrigger& a, const ShapeTrigger& b) { return a.cycle < b.cycle; });
    top.checked([&] { validate(s.system); });
    return s;
  }

 private:
  static void read_hands(const Table& t, HandsSetup& h) {
    t.allow({"scale", "origin", "size", "contact_scale", "spacing", "frame_rate", "cycles_per_frame",
             "grab"});
    h.hand.scale = t.number("scale", h.hand.scale);
    h.hand.origin = t.vec("origin", h.hand.origin);
    h.hand.size = t.number("size", h.hand.size);
    h.hand.contact_scale = t.number("contact_scale", h.hand.contact_scale);
    h.hand.spacing = t.number("spacing", h.hand.spacing);
    h.frame_rate_hz = t.number("frame_rate", h.frame_rate_hz);
    h.cycles_per_frame = t.count("cycles_per_frame", h.cycles_per_frame);
    if (!(h.frame_rate_hz > 0)) t.fail_key("frame_rate", "must be > 0 (frames per second)");
    if (h.cycles_per_frame == 0) t.fail_key("cycles_per_frame", "must be >= 1");
    t.checked([&] { validate(h.hand); });
    if (t.has("grab")) {
      const Table g = t.sub("grab");
      g.allow({"pinch_close_m", "pinch_open_m", "fist_close_m", "fist_open_m", "radius", "stiffness"});
      h.grab.pinch_close_m = g.number("pinch_close_m", h.grab.pinch_close_m);
      h.grab.pinch_open_m = g.number("pinch_open_m", h.grab.pinch_open_m);
      h.grab.fist_close_m = g.number("fist_close_m", h.grab.fist_close_m);
      h.grab.fist_open_m = g.number("fist_open_m", h.grab.fist_open_m);
      h.grab.radius = g.number("radius", h.grab.radius);
      h.grab.stiffness = g.number("stiffness", h.grab.stiffness);
      g.checked([&] { validate(h.grab); });
    }
  }

  static void read_haptics(const Table& t, HandsSetup& h) {
    t.allow({"force_full", "speed_full", "b_low", "b_high", "five_levels", "servo_interval_s",
             "servo_hysteresis", "hold_frames", "parts_left", "parts_right"});
    HapticMapping& m = h.haptic;
    m.force_full = t.number("force_full", m.force_full);
    m.speed_full = t.number("speed_full", m.speed_full);
    m.b_low = t.number("b_low", m.b_low);
    m.b_high = t.number("b_high", m.b_high);
    m.five_levels = t.boolean("five_levels", m.five_levels);
    m.servo_interval_s = t.number("servo_interval_s", m.servo_interval_s);
    m.servo_hysteresis = int(t.count32("servo_hysteresis", std::uint32_t(m.servo_hysteresis)));
    m.hold_frames = int(t.count32("hold_frames", std::uint32_t(m.hold_frames)));
    t.checked([&] { validate(m); });
    read_parts(t, "parts_left", h.parts_left);
    read_parts(t, "parts_right", h.parts_right);
  }

  static void read_parts(const Table& t, std::string_view key,
                         std::array<std::uint8_t, haptic_site_count>& parts) {
    const toml::node* n = t.t.get(key);
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a || a->size() != haptic_site_count)
      t.fail_key(key, "must be 6 part IDs (thumb, index, middle, ring, little, wrist), like "
                      "[0x10, 0x11, 0x12, 0x13, 0x14, 0x15]");
    for (std::size_t i = 0; i < haptic_site_count; ++i) {
      const toml::node& e = *a->get(i);
      if (!e.is_integer() || e.as_integer()->get() < 0 || e.as_integer()->get() > 255)
        t.fail(e.source(), t.name(key) + " must hold part IDs from 0 to 255 (0x00 to 0xFF)");
      parts[i] = std::uint8_t(e.as_integer()->get());
    }
  }

  void read_object(const Table& t, Scene& s) {
    t.allow({"name", "type", "k_pp", "k_aa", "k_ap", "anchor_distance", "n_sections",
             "section_length", "bridge", "twist_brace", "bridge_all_corners", "ei", "radius", "size", "spacing", "cutoff", "k", "placement",
             "origin", "direction", "path", "smooth", "count", "box_min", "box_max", "seed",
             "fix_anchor_sets", "fix_particles", "load", "shape", "file", "model", "hydrogens",
             "waters", "angstrom_per_unit", "k_spring", "b_weight", "b_factor"});
    if (!t.has("name")) t.fail(t.t.source(), "[" + t.where + "] needs a 'name'");
    const std::string name = t.string("name", "");
    for (const SceneObject& o : s.objects)
      if (o.name == name) t.fail_key("name", "'" + name + "' is used by another object");
    Builder b;
    b.type = t.choice("type", "tensegrity", {"tensegrity", "spring_compound", "molecule"});
    if (b.type == "molecule") {
      read_molecule_object(t, b);
    } else if (b.type == "tensegrity") {
      b.tensegrity = read_tensegrity(t, s.units);
      b.length = tensegrity_length(b.tensegrity);
    } else {
      const auto size = t.size3("size", {10, 1, 1});
      const double spacing = t.number("spacing", 1.0);
      if (!(spacing > 0)) t.fail_key("spacing", "must be > 0");
      b.compound_points = lattice_points(size, spacing);
      b.cutoff = t.number("cutoff", 1.5 * spacing);
      b.k = t.number("k", b.k);
      b.radius = t.number("radius", b.radius);
      b.length = (size[0] - 1) * spacing;
    }
    const std::string placement = t.choice("placement", "explicit", {"explicit", "lattice", "random"});
    if (placement != "explicit" && t.has("path"))
      t.fail_key("path", "a path places one object; use placement = \"explicit\"");
    if (b.type != "tensegrity" && t.has("path"))
      t.fail_key("path", "only tensegrity filaments follow a path");

    const double b_factor = t.number("b_factor", 0);
    if (!(b_factor >= 0)) t.fail_key("b_factor", "must be >= 0 (Angstrom^2)");
    if (b.type == "molecule" && t.has("b_factor"))
      t.fail_key("b_factor", "a molecule's particles carry their own B-factors");
    std::vector<ObjectNodes> built;
    const auto next_id = [&] { return std::uint32_t(s.objects.size() + built.size()); };
    t.checked([&] {
      if (placement == "explicit") {
        built.push_back(b.type == "tensegrity" ? b.at(s.system, read_line(t), next_id())
                                               : b.at(s.system, Pose{t.vec("origin", {}),
                                                                     t.vec("direction", {1, 0, 0})},
                                                      next_id()));
      } else if (placement == "lattice") {
        const Pose first{t.vec("origin", {}), t.vec("direction", {1, 0, 0})};
        for (const Pose& p : lattice_poses(t.size3("count", {1, 1, 1}), t.vec("spacing", {5, 5, 5}), first))
          built.push_back(b.at(s.system, p, next_id()));
      } else {
        if (!t.has("box_min") || !t.has("box_max"))
          t.fail(t.t.source(), "[" + t.where + "] random placement needs box_min and box_max");
        RandomPlacement r;
        r.count = t.count32("count", 1);
        r.box_min = t.vec("box_min", {});
        r.box_max = t.vec("box_max", {});
        r.seed = t.count("seed", 1);
        Occupancy occupied(2 * max_radius(s.system, b) + 0.1);
        for (const SceneObject& o : s.objects) occupied.add(s.system, o.nodes);
        built = place_random(
            s.system, r, [&](System& sys, const Pose& p, std::uint32_t id) { return b.at(sys, p, id); },
            b.length, next_id(), occupied);
      }
    });

    // Shapes: the built one, and any [[object.shape]] along another path.
    std::map<std::string, std::vector<double>> shapes;
    if (t.has("shape")) {
      if (b.type != "tensegrity" || placement != "explicit")
        t.fail_key("shape", "shapes are for one tensegrity filament placed explicitly");
      const toml::array* a = t.t.get("shape")->as_array();
      if (!a) t.fail_key("shape", "must be written as [[object.shape]] tables");
      for (std::size_t i = 0; i < a->size(); ++i) {
        if (!a->get(i)->is_table()) t.fail_key("shape", "must be written as [[object.shape]] tables");
        const Table st{*a->get(i)->as_table(), t.where + ".shape[" + std::to_string(i) + "]", file_};
        st.allow({"name", "path", "smooth"});
        const std::string shape = st.string("name", "");
        if (shape.empty() || shape == "initial" || shapes.count(shape))
          st.fail(st.t.source(), "[" + st.where + "] needs a 'name' of its own (not 'initial')");
        System scratch;
        st.checked([&] { shapes[shape] = rest_lengths(scratch, b.at(scratch, read_line(st), 0)); });
      }
    }
    const std::vector<std::int64_t> fixed_sets = indices(t, "fix_anchor_sets");
    const std::vector<std::int64_t> fixed_particles = indices(t, "fix_particles");
    std::optional<std::pair<std::uint32_t, Vec3d>> load;
    if (t.has("load")) {
      const Table lt = t.sub("load");
      lt.allow({"end_particles", "force"});
      load = {lt.count32("end_particles", 1), lt.vec("force", {})};
    }
    for (ObjectNodes& obj : built) {
      for (std::int64_t i : fixed_sets) {
        if (obj.anchor_sets.empty()) t.fail_key("fix_anchor_sets", "this object has no anchor sets");
        for (std::uint32_t n : obj.anchor_sets[wrap(t, "fix_anchor_sets", i, obj.anchor_sets.size())])
          s.system.nodes.fixed[n] = 1;
      }
      for (std::int64_t i : fixed_particles)
        s.system.nodes.fixed[obj.particles[wrap(t, "fix_particles", i, obj.particles.size())]] = 1;
      if (load) {
        if (load->first > obj.particles.size())
          t.fail_key("load", "end_particles is larger than the object (" +
                                 std::to_string(obj.particles.size()) + " particles)");
        if (s.loads.empty()) s.loads.assign(s.system.nodes.size(), {});
        s.loads.resize(s.system.nodes.size());
        for (std::size_t k = obj.particles.size() - load->first; k < obj.particles.size(); ++k)
          s.loads[obj.particles[k]] = load->second;
      }
      SceneObject so{name, b.type, obj, shapes, b.tensegrity};
      so.b_factor = b_factor;
      so.shapes["initial"] = rest_lengths(s.system, obj);
      s.objects.push_back(std::move(so));
    }
    if (!s.loads.empty()) s.loads.resize(s.system.nodes.size());
  }

  // A molecule from a PDB / mmCIF file, relative to the scene file's folder.
  void read_molecule_object(const Table& t, Builder& b) const {
    if (!t.has("file")) t.fail(t.t.source(), "[" + t.where + "] a molecule needs a 'file'");
    std::filesystem::path file = t.string("file", "");
    if (file.is_relative()) file = std::filesystem::path(file_).parent_path() / file;
    ReadOptions read;
    read.hydrogens = t.boolean("hydrogens", false);
    read.waters = t.boolean("waters", false);
    try {
      b.molecule = std::make_shared<const Molecule>(read_molecule(file.string(), read));
    } catch (const ParameterError& e) {
      t.fail_key("file", e.what());
    }
    b.coarse = t.choice("model", "atomic", {"atomic", "coarse"}) == "coarse";
    // One length unit in Angstrom: the scene's units when they have a length (the molecule
    // preset: 3.4), else 3.4.
    const double unit = t.number("angstrom_per_unit",
                                 units_.diameter_m != 1 ? units_.diameter_m * 1e10 : 3.4);
    if (!(unit > 0)) t.fail_key("angstrom_per_unit", "must be > 0");
    b.atomic.angstrom_per_unit = b.coarse_params.angstrom_per_unit = unit;
    b.atomic.cutoff_angstrom = t.number("cutoff", b.atomic.cutoff_angstrom);
    b.atomic.k = b.coarse_params.spring_k = t.number("k_spring", b.atomic.k);
    if (!(b.atomic.cutoff_angstrom > 0)) t.fail_key("cutoff", "must be > 0 (Angstrom)");
    if (!(b.atomic.k > 0)) t.fail_key("k_spring", "must be > 0");
    if (b.coarse) {
      b.coarse_params.k = t.count32("k", b.coarse_params.k);
      b.coarse_params.seed = t.count("seed", b.coarse_params.seed);
      b.coarse_params.b_weight = t.number("b_weight", b.coarse_params.b_weight);
      t.checked([&] {
        b.coarse_model = std::make_shared<const CoarseModel>(coarse_grain(*b.molecule, b.coarse_params));
      });
    }
  }

  static double max_radius(const System& s, const Builder& b) {
    double r = b.type == "tensegrity" ? b.tensegrity.particle_radius : b.radius;
    for (std::size_t i = 0; i < s.nodes.size(); ++i) r = std::max(r, s.nodes.radius[i]);
    return r;
  }

  // A list of indices, negative ones counting from the end (-1: the last).
  std::vector<std::int64_t> indices(const Table& t, std::string_view key) const {
    std::vector<std::int64_t> out;
    const toml::node* n = t.t.get(key);
    if (!n) return out;
    const toml::array* a = n->as_array();
    if (!a) t.fail_key(key, "must be an array of whole numbers, like [0] or [0, -1]");
    for (std::size_t i = 0; i < a->size(); ++i) {
      if (!a->get(i)->is_integer())
        t.fail(a->get(i)->source(), t.name(key) + " must hold whole numbers");
      out.push_back(a->get(i)->as_integer()->get());
    }
    return out;
  }
  static std::size_t wrap(const Table& t, std::string_view key, std::int64_t i, std::size_t n) {
    const std::int64_t j = i < 0 ? std::int64_t(n) + i : i;
    if (j < 0 || j >= std::int64_t(n))
      t.fail_key(key, "index " + std::to_string(i) + " is out of range (" + std::to_string(n) +
                          " in this object)");
    return std::size_t(j);
  }

  const SceneObject& find(const Scene& s, const Table& t, std::string_view key) const {
    const std::string name = t.string(key, "");
    for (const SceneObject& o : s.objects)
      if (o.name == name) return o;
    t.fail_key(key, "no object is named '" + name + "'");
  }

  void read_joint(const Table& t, Scene& s) {
    t.allow({"type", "a", "b", "k", "hinge_axis"});
    if (!t.has("a") || !t.has("b")) t.fail(t.t.source(), "[" + t.where + "] needs 'a' and 'b'");
    const SceneObject& a = find(s, t, "a");
    const SceneObject& b = find(s, t, "b");
    JointParams p;
    const std::string type = t.choice("type", "ball_and_socket", {"hinge", "rotational", "ball_and_socket"});
    p.kind = type == "hinge" ? JointKind::hinge
             : type == "rotational" ? JointKind::rotational : JointKind::ball_and_socket;
    p.k = t.number("k", p.k);
    if (t.has("hinge_axis")) p.hinge_axis = t.vec("hinge_axis", {});
    const ObjectNodes na = a.nodes, nb = b.nodes;
    t.checked([&] { add_joint(s.system, na, nb, p, std::uint32_t(s.objects.size())); });
    if (!s.loads.empty()) s.loads.resize(s.system.nodes.size());
  }

  // A trap spring pulling one particle of an object towards its position plus `offset`, until
  // `release` (0: never).
  void read_trap(const Table& t, Scene& s) {
    t.allow({"object", "particle", "offset", "stiffness", "release"});
    if (!t.has("object")) t.fail(t.t.source(), "[" + t.where + "] needs 'object'");
    const SceneObject& o = find(s, t, "object");
    const std::uint64_t index = t.count("particle", 0);
    if (index >= o.nodes.particles.size())
      t.fail_key("particle", "is " + std::to_string(index) + "; object '" + o.name + "' has " +
                                 std::to_string(o.nodes.particles.size()) + " particles");
    SceneTrap trap;
    trap.node = o.nodes.particles[index];
    trap.target = s.system.nodes.position[trap.node] + t.vec("offset", {});
    trap.stiffness = t.number("stiffness", 0.01);
    if (!(trap.stiffness >= 0)) t.fail_key("stiffness", "must be >= 0");
    trap.release_cycle = t.count("release", 0);
    s.traps.push_back(trap);
  }

  void read_trigger(const Table& t, Scene& s) {
    t.allow({"cycle", "object", "shape"});
    if (!t.has("cycle") || !t.has("object") || !t.has("shape"))
      t.fail(t.t.source(), "[" + t.where + "] needs 'cycle', 'object' and 'shape'");
    const SceneObject& o = find(s, t, "object");
    ShapeTrigger trig{t.count("cycle", 0), o.name, t.string("shape", "")};
    if (!o.shapes.count(trig.shape)) {
      std::string names;
      for (const auto& [n, v] : o.shapes) names += " " + n;
      t.fail_key("shape", "object '" + o.name + "' has no shape '" + trig.shape + "' (it has:" + names + ")");
    }
    s.triggers.push_back(trig);
  }

  std::string file_;
  Units units_;
};

}  // namespace

Scene parse_scene(const std::string& text, const std::string& name) {
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw SceneError(name + ":" + std::to_string(e.source().begin.line) + ":" +
                     std::to_string(e.source().begin.column) + ": " + std::string(e.description()));
  }
  return SceneReader(name).read(root);
}

Scene load_scene(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw SceneError(file.string() + ": cannot read the scene file (does it exist?)");
  std::stringstream text;
  text << in.rdbuf();
  return parse_scene(text.str(), file.string());
}

}  // namespace tsg
