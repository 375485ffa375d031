// The scene reader: parses every table of a scene file through its parameter table (parsing
// only) and builds the System from what it read (placement, shapes, fixed nodes, loads, joints,
// traps, triggers). Object types come from the registry (scene/object_types.h).
#include "scene/scene.h"

#include <toml++/toml.h>

#include <algorithm>
#include <fstream>
#include <optional>
#include <sstream>

#include "io/trajectory.h"
#include "model/centre_line.h"
#include "model/joint.h"
#include "scene/object_types.h"
#include "scene/scene_spec.h"
#include "scene/toml_table.h"

namespace tsg {
namespace {

struct ObjectEntry {
  Table t;
  ObjectCommon common;
  PlacementSpec place;
  std::unique_ptr<ObjectBuilder> builder;
  std::vector<std::pair<Table, ShapeSpec>> shapes;
  std::optional<LoadSpec> load;
};

template <class S>
struct Entry {
  Table t;
  S spec;
};

template <class S>
Entry<S> read_entry(const Table& t, const std::vector<RenamedKey>& renamed = {}) {
  t.allow(keys_of<S>(), renamed);
  Entry<S> e{t, {}};
  read_fields(t, e.spec);
  return e;
}

std::vector<double> rest_lengths(const System& s, const ObjectNodes& obj) {
  std::vector<double> out;
  for (std::size_t i = 0; i < obj.spring_count; ++i)
    out.push_back(s.springs[obj.first_spring + i].rest);
  return out;
}

constexpr const char* built_shape = "initial";

std::vector<std::string> joined(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The keys every object has: ObjectCommon's, the placement's, and the subtables.
std::vector<std::string> common_object_keys() {
  return joined(keys_of<ObjectCommon, PlacementSpec>(), {"load", "shape"});
}

}  // namespace

std::vector<std::string> SceneObject::shape_names() const {
  std::vector<std::string> names{built_shape};
  for (const auto& [name, rest] : shapes) names.push_back(name);
  std::sort(names.begin(), names.end());
  return names;
}

std::optional<std::vector<double>> Scene::shape(const SceneObject& o,
                                                const std::string& name) const {
  if (name == built_shape) return rest_lengths(system, o.nodes);
  const auto it = o.shapes.find(name);
  if (it == o.shapes.end()) return std::nullopt;
  return it->second;
}

struct ParsedScene::Parts {
  std::string file;
  toml::table root;
  Scene head;  // units, environment, run, output, hands: all that is not built
  std::vector<ObjectEntry> objects;
  std::vector<Entry<JointSpec>> joints;
  std::vector<Entry<TrapSpec>> traps;
  std::vector<Entry<TriggerSpec>> triggers;
};

namespace {

Units read_units(const Table& t) {
  t.allow(keys_of<UnitsPreset, Units>());
  UnitsPreset p;
  read_fields(t, p);
  Units u = p.preset == "microtubule" ? microtubule_units()
            : p.preset == "molecule"  ? molecule_units()
                                      : Units{};
  if (t.has("diameter_m") || t.has("mass_kg") || t.has("cycle_s")) u.name = "user";
  if (t.has("cycle_s")) u.real_time = true;
  if (t.has("diameter_m")) u.real_length = true;
  read_fields(t, u);
  return u;
}

void read_parts(const Table& t, std::string_view key,
                std::array<std::uint8_t, haptic_site_count>& parts) {
  const toml::node* n = t.t.get(key);
  if (!n) return;
  const toml::array* a = n->as_array();
  if (!a || a->size() != haptic_site_count)
    t.fail_key(key,
               "must be 6 part IDs (thumb, index, middle, ring, little, wrist), like "
               "[0x10, 0x11, 0x12, 0x13, 0x14, 0x15]");
  for (std::size_t i = 0; i < haptic_site_count; ++i) {
    const toml::node& e = *a->get(i);
    if (!e.is_integer() || e.as_integer()->get() < 0 || e.as_integer()->get() > 255)
      t.fail(e.source(), t.name(key) + " must hold part IDs from 0 to 255 (0x00 to 0xFF)");
    parts[i] = std::uint8_t(e.as_integer()->get());
  }
}

void read_hands(const Table& t, HandsSetup& h) {
  t.allow(joined(keys_of<HandConfig, HandsSetup>(), {"grab"}));
  read_fields(t, h.hand);
  read_fields(t, h);
  t.checked([&] { validate(h.hand); });
  if (t.has("grab")) {
    const Table g = t.sub("grab");
    g.allow(keys_of<GrabConfig>());
    read_fields(g, h.grab);
    g.checked([&] { validate(h.grab); });
  }
}

void read_haptics(const Table& t, HandsSetup& h) {
  t.allow(joined(keys_of<HapticMapping>(), {"parts_left", "parts_right"}));
  read_fields(t, h.haptic);
  t.checked([&] { validate(h.haptic); });
  read_parts(t, "parts_left", h.parts_left);
  read_parts(t, "parts_right", h.parts_right);
}

// An object's keys: the common ones and its type's; a key of another type, or a renamed one,
// is refused with what to write instead.
void allow_object_keys(const Table& t, const ObjectType& type) {
  const std::vector<std::string> own = joined(common_object_keys(), type.keys());
  for (auto&& [k, v] : t.t) {
    const std::string key(k.str());
    if ((key == "spacing" || key == "count") && v.is_array())
      t.fail(v.source(),
             t.name(key) + ": the lattice placement's key is now 'lattice_" + key + "'");
    if (std::find(own.begin(), own.end(), key) != own.end()) continue;
    for (const ObjectType& other : object_types()) {
      const std::vector<std::string> theirs = other.keys();
      if (&other != &type && std::find(theirs.begin(), theirs.end(), key) != theirs.end())
        t.fail(k.source(), t.name(key) + ": a key of " + other.name +
                               " objects; this object's "
                               "type is " +
                               type.name);
    }
  }
  std::vector<RenamedKey> renamed = type.renamed;
  renamed.push_back({"seed", "'placement_seed' (random placement)"});
  t.allow(own, renamed, " (type " + type.name + ")");
}

ObjectEntry read_object(const Table& t, const ParsedScene::Parts& p, const SceneContext& c) {
  ObjectEntry e{t, {}, {}, nullptr, {}, {}};
  std::string names;
  for (const ObjectType& type : object_types()) names += (names.empty() ? "" : ", ") + type.name;
  std::string type_name = e.common.type;
  t.read("type", type_name);
  const ObjectType* type = find_object_type(type_name);
  if (!type) t.fail_key("type", "must be one of " + names + "; got '" + type_name + "'");
  allow_object_keys(t, *type);
  read_fields(t, e.common);
  read_fields(t, e.place);
  for (const ObjectEntry& o : p.objects)
    if (o.common.name == e.common.name)
      t.fail_key("name", "'" + e.common.name + "' is used by another object");
  e.builder = type->read(t, c);
  if (e.place.placement != "explicit" && t.has("path"))
    t.fail_key("path", "a path places one object; use placement = \"explicit\"");
  if (!e.builder->follows_paths() && t.has("path"))
    t.fail_key("path", "only tensegrity filaments follow a path");
  if (e.builder->has_own_b_factors() && t.has("b_factor"))
    t.fail_key("b_factor", "a molecule's particles carry their own B-factors");
  if (e.place.placement == "random" && (!t.has("box_min") || !t.has("box_max")))
    t.fail_here("random placement needs box_min and box_max");
  if (t.has("shape")) {
    if (!e.builder->follows_paths() || e.place.placement != "explicit")
      t.fail_key("shape", "shapes are for one tensegrity filament placed explicitly");
    for (const Table& st : t.array_of_tables("shape")) {
      Entry<ShapeSpec> shape = read_entry<ShapeSpec>(st);
      if (shape.spec.name.empty() || shape.spec.name == built_shape)
        st.fail_here("needs a 'name' of its own (not 'initial')");
      for (const auto& [other, spec] : e.shapes)
        if (spec.name == shape.spec.name) st.fail_key("name", "is used by another shape");
      e.shapes.emplace_back(st, shape.spec);
    }
  }
  if (t.has("load")) e.load = read_entry<LoadSpec>(t.sub("load")).spec;
  return e;
}

std::unique_ptr<ParsedScene::Parts> read_parts(std::unique_ptr<ParsedScene::Parts> p) {
  const Table top{p->root, "", p->file};
  top.allow({"units", "environment", "run", "output", "object", "joint", "trigger", "trap", "hands",
             "haptics"});
  Scene& s = p->head;
  s.file = p->file;
  if (top.has("units")) s.units = read_units(top.sub("units"));
  if (top.has("environment")) {
    const Table t = top.sub("environment");
    t.allow(keys_of<Environment>());
    read_fields(t, s.environment);
    t.checked([&] { validate(s.environment); });
  }
  if (top.has("run")) {
    const Table t = top.sub("run");
    t.allow(keys_of<Scene>());
    read_fields(t, s);
  }
  if (top.has("output")) {
    const Table t = top.sub("output");
    t.allow(keys_of<SceneOutput>());
    read_fields(t, s.output);
    // Relative outputs land in the run's output folder (--out) and stay there.
    for (const auto& [key, file] :
         {std::pair<const char*, const std::string&>{"trajectory", s.output.trajectory},
          {"observables", s.output.observables}})
      for (const std::filesystem::path& part : std::filesystem::path(file))
        if (part == "..")
          t.fail_key(key, std::string("a relative output path stays inside the output folder "
                                      "(no '..'), got \"") +
                              file + "\"");
    if (!s.output.trajectory.empty() && trajectory_format(s.output.trajectory).empty())
      t.fail_key("trajectory",
                 "the suffix says the format: .xyz (extended XYZ) or .dcd "
                 "(CHARMM DCD), got \"" +
                     s.output.trajectory + "\"");
  }
  if (top.has("hands")) read_hands(top.sub("hands"), s.hands);
  if (top.has("haptics")) read_haptics(top.sub("haptics"), s.hands);
  const std::vector<Table> objects = top.array_of_tables("object");
  if (objects.empty())
    top.fail(p->root.source(), "the scene has no objects; add an [[object]] table");
  const SceneContext context{p->file, s.units, s.environment.overdamped()};
  for (const Table& t : objects) p->objects.push_back(read_object(t, *p, context));
  for (const Table& t : top.array_of_tables("joint"))
    p->joints.push_back(read_entry<JointSpec>(t, {{"k", "'k_spring' (the spring constant)"}}));
  for (const Table& t : top.array_of_tables("trap")) p->traps.push_back(read_entry<TrapSpec>(t));
  for (const Table& t : top.array_of_tables("trigger"))
    p->triggers.push_back(read_entry<TriggerSpec>(t));
  return p;
}

const SceneObject& find_object(const Scene& s, const Table& t, std::string_view key,
                               const std::string& name) {
  for (const SceneObject& o : s.objects)
    if (o.name == name) return o;
  t.fail_key(key, "no object is named '" + name + "'");
}

std::size_t wrap(const Table& t, std::string_view key, std::int64_t i, std::size_t n) {
  const std::int64_t j = i < 0 ? std::int64_t(n) + i : i;
  if (j < 0 || j >= std::int64_t(n))
    t.fail_key(key, "index " + std::to_string(i) + " is out of range (" + std::to_string(n) +
                        " in this object)");
  return std::size_t(j);
}

double largest_radius(const System& s, double r) {
  for (std::size_t i = 0; i < s.nodes.size(); ++i) r = std::max(r, s.nodes.radius[i]);
  return r;
}

void build_object(ObjectEntry& e, Scene& s, const SceneProgress& progress) {
  const Table& t = e.t;
  const PlacementSpec& pl = e.place;
  const ObjectBuilder& b = *e.builder;
  e.builder->prepare(progress);
  std::vector<ObjectNodes> built;
  const auto next_id = [&] { return std::uint32_t(s.objects.size() + built.size()); };
  t.checked([&] {
    if (pl.placement == "explicit") {
      built.push_back(t.has("path")
                          ? b.build_along(s.system, CentreLine::path(pl.path, pl.smooth), next_id())
                          : b.build(s.system, Pose{pl.origin, pl.direction}, next_id()));
    } else if (pl.placement == "lattice") {
      for (const Pose& pose :
           lattice_poses(pl.lattice_count, pl.lattice_spacing, {pl.origin, pl.direction}))
        built.push_back(b.build(s.system, pose, next_id()));
    } else {
      RandomPlacement r;
      r.count = pl.count;
      r.box_min = pl.box_min;
      r.box_max = pl.box_max;
      r.seed = pl.placement_seed;
      Occupancy occupied(2 * largest_radius(s.system, b.max_radius()) + 0.1);
      for (const SceneObject& o : s.objects) occupied.add(s.system, o.nodes);
      built = place_random(
          s.system, r,
          [&](System& sys, const Pose& pose, std::uint32_t id) { return b.build(sys, pose, id); },
          b.length(), next_id(), occupied);
    }
  });
  // Shapes: the built one, and any [[object.shape]] along another path.
  std::map<std::string, std::vector<double>> shapes;
  for (const auto& [st, shape] : e.shapes) {
    System scratch;
    st.checked([&] {
      shapes[shape.name] = rest_lengths(
          scratch, b.build_along(scratch, CentreLine::path(shape.path, shape.smooth), 0));
    });
  }
  for (ObjectNodes& obj : built) {
    for (std::int64_t i : e.common.fix_anchor_sets) {
      if (obj.anchor_sets.empty()) t.fail_key("fix_anchor_sets", "this object has no anchor sets");
      for (std::uint32_t n : obj.anchor_sets[wrap(t, "fix_anchor_sets", i, obj.anchor_sets.size())])
        s.system.nodes.fixed[n] = 1;
    }
    for (std::int64_t i : e.common.fix_particles)
      s.system.nodes.fixed[obj.particles[wrap(t, "fix_particles", i, obj.particles.size())]] = 1;
    if (e.load) {
      if (e.load->end_particles > obj.particles.size())
        t.fail_key("load", "end_particles is larger than the object (" +
                               std::to_string(obj.particles.size()) + " particles)");
      s.loads.resize(s.system.nodes.size());
      for (std::size_t k = obj.particles.size() - e.load->end_particles; k < obj.particles.size();
           ++k)
        s.loads[obj.particles[k]] = e.load->force;
    }
    SceneObject so{e.common.name, e.common.type, obj, shapes, b.tensegrity()};
    so.b_factor = e.common.b_factor;
    s.objects.push_back(std::move(so));
  }
  if (!s.loads.empty()) s.loads.resize(s.system.nodes.size());
}

void build_joint(const Entry<JointSpec>& e, Scene& s) {
  const JointSpec& j = e.spec;
  const ObjectNodes a = find_object(s, e.t, "a", j.a).nodes;
  const ObjectNodes b = find_object(s, e.t, "b", j.b).nodes;
  JointParams p;
  p.kind = j.type == "hinge"        ? JointKind::hinge
           : j.type == "rotational" ? JointKind::rotational
                                    : JointKind::ball_and_socket;
  p.k = j.k_spring;
  if (!(j.hinge_axis == Vec3d{})) p.hinge_axis = j.hinge_axis;
  e.t.checked([&] { add_joint(s.system, a, b, p, std::uint32_t(s.objects.size())); });
  if (!s.loads.empty()) s.loads.resize(s.system.nodes.size());
}

// A trap spring pulling one particle of an object towards its position plus `offset`, until
// `release` (0: never).
void build_trap(const Entry<TrapSpec>& e, Scene& s) {
  const TrapSpec& spec = e.spec;
  const SceneObject& o = find_object(s, e.t, "object", spec.object);
  if (spec.particle >= o.nodes.particles.size())
    e.t.fail_key("particle", "is " + std::to_string(spec.particle) + "; object '" + o.name +
                                 "' has " + std::to_string(o.nodes.particles.size()) +
                                 " particles");
  SceneTrap trap;
  trap.node = o.nodes.particles[spec.particle];
  trap.target = s.system.nodes.position[trap.node] + spec.offset;
  trap.stiffness = spec.stiffness;
  trap.release_cycle = spec.release;
  s.traps.push_back(trap);
}

void build_trigger(const Entry<TriggerSpec>& e, Scene& s) {
  const TriggerSpec& spec = e.spec;
  const SceneObject& o = find_object(s, e.t, "object", spec.object);
  if (!s.shape(o, spec.shape)) {
    std::string names;
    for (const std::string& n : o.shape_names()) names += " " + n;
    e.t.fail_key("shape", "object '" + o.name + "' has no shape '" + spec.shape +
                              "' (it has:" + names + ")");
  }
  s.triggers.push_back({spec.cycle, o.name, spec.shape});
}

}  // namespace

ParsedScene::ParsedScene(std::unique_ptr<Parts> parts) : parts_(std::move(parts)) {}
ParsedScene::ParsedScene(ParsedScene&&) noexcept = default;
ParsedScene::~ParsedScene() = default;

Scene ParsedScene::build(const SceneProgress& progress) {
  Parts& p = *parts_;
  Scene s = p.head;
  s.system.units = s.units;
  for (ObjectEntry& e : p.objects) build_object(e, s, progress);
  for (const auto& e : p.joints) build_joint(e, s);
  for (const auto& e : p.triggers) build_trigger(e, s);
  for (const auto& e : p.traps) build_trap(e, s);
  std::stable_sort(s.triggers.begin(), s.triggers.end(),
                   [](const ShapeTrigger& a, const ShapeTrigger& b) { return a.cycle < b.cycle; });
  const Table top{p.root, "", p.file};
  top.checked([&] { validate(s.system); });
  return s;
}

namespace {

// toml++ recurses once per part of a dotted key (a table header [a.b.c] or a key a.b.c = 1) and
// overflows the stack some 40,000 parts deep: keys are refused past this many parts before it
// parses. (Dots are counted outside quotes, before a line's '=' or '#'.)
constexpr std::size_t max_key_parts = 100;

void check_key_depth(const std::string& text, const std::string& name) {
  std::size_t line = 1, column = 0, dots = 0;
  bool key = true;
  char quote = 0;
  for (const char ch : text) {
    ++column;
    if (ch == '\n') {
      ++line, column = 0, dots = 0, key = true, quote = 0;
    } else if (quote) {
      if (ch == quote) quote = 0;
    } else if (key) {
      if (ch == '"' || ch == '\'') quote = ch;
      if (ch == '=' || ch == '#') key = false;
      if (ch == '.' && ++dots >= max_key_parts)
        throw SceneError(name + ":" + std::to_string(line) + ":" + std::to_string(column) +
                         ": a key of more than " + std::to_string(max_key_parts) + " dotted parts");
    }
  }
}

}  // namespace

ParsedScene read_scene(const std::string& text, const std::string& name) {
  check_key_depth(text, name);
  auto parts = std::make_unique<ParsedScene::Parts>();
  parts->file = name;
  try {
    parts->root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw SceneError(name + ":" + std::to_string(e.source().begin.line) + ":" +
                     std::to_string(e.source().begin.column) + ": " + std::string(e.description()));
  }
  return ParsedScene(read_parts(std::move(parts)));
}

Scene parse_scene(const std::string& text, const std::string& name) {
  return read_scene(text, name).build();
}

Scene load_scene(const std::filesystem::path& file, const SceneProgress& progress) {
  // A FIFO would block for ever and /dev/zero never end: a scene file is a regular file of text.
  std::error_code error;
  if (std::filesystem::exists(file, error) && !std::filesystem::is_regular_file(file, error))
    throw SceneError(file.string() + ": not a regular file (a scene file is TOML text)");
  if (std::filesystem::is_regular_file(file, error) &&
      std::filesystem::file_size(file, error) > max_scene_bytes)
    throw SceneError(file.string() + ": larger than " + std::to_string(max_scene_bytes >> 20) +
                     " MiB: not a scene file (positions belong in a molecule file or a path)");
  std::ifstream in(file);
  if (!in) throw SceneError(file.string() + ": cannot read the scene file (does it exist?)");
  std::stringstream text;
  text << in.rdbuf();
  return read_scene(text.str(), file.string()).build(progress);
}

}  // namespace tsg
