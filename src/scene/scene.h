// A scene file (TOML, docs/scenes.md): units, environment, objects and their placement, joints,
// loads, shape triggers, outputs and run length, parsed into a System ready to simulate.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/environment.h"
#include "core/error.h"
#include "core/system.h"
#include "core/units.h"
#include "interact/grab.h"
#include "interact/haptic_rendering.h"
#include "interact/particle_hand.h"
#include "model/object.h"
#include "model/tensegrity.h"

namespace tsg {

// A scene the program refuses: the message starts with "file:line:column:" and names the key.
struct SceneError : ParameterError {
  using ParameterError::ParameterError;
};

struct SceneObject {
  std::string name;  // copies of a placement share it
  std::string type;  // "tensegrity" or "spring_compound"
  ObjectNodes nodes;
  // Rest lengths of the object's springs for each shape the scene names ([[object.shape]]).
  // The shape "initial", the built one, is not kept here: it is the scene's system's
  // (Scene::shape), so that the copies of a placement keep nothing of their own.
  std::map<std::string, std::vector<double>> shapes;
  std::vector<std::string> shape_names() const;  // sorted, "initial" among them
  TensegrityParams params;  // tensegrity objects: what they were built from (ei calibrated)
  double b_factor = 0;  // objects without atoms: the B-factor a haptic finger feels (Angstrom^2)
};

// Tracked hands in the scene ([hands], [hands.grab], [haptics]; docs/haptics.md).
struct HandsSetup {
  HandConfig hand;
  GrabConfig grab;
  HapticMapping haptic;
  double frame_rate_hz = 90;  // tracking samples and haptic frames per second
  std::uint64_t cycles_per_frame = 100;
  // Glove part IDs of each hand's sites (thumb, index, middle, ring, little, wrist).
  std::array<std::uint8_t, haptic_site_count> parts_left{0x20, 0x21, 0x22, 0x23, 0x24, 0x25};
  std::array<std::uint8_t, haptic_site_count> parts_right{0x10, 0x11, 0x12, 0x13, 0x14, 0x15};
};

// At `cycle`, every object named `object` takes the rest lengths of `shape`.
struct ShapeTrigger {
  std::uint64_t cycle = 0;
  std::string object, shape;
};

// A trap spring on one node towards a fixed target, removed at release_cycle (0: never).
struct SceneTrap {
  std::uint32_t node = 0;
  Vec3d target{};
  double stiffness = 0;
  std::uint64_t release_cycle = 0;
};

struct SceneOutput {
  std::string trajectory;  // relative to the run's output folder; empty: none
  std::uint64_t trajectory_every = 100;
  std::string observables;  // CSV; empty: none
  std::uint64_t observables_every = 10;
};

struct Scene {
  std::filesystem::path file;
  Units units;
  Environment environment;
  System system;
  std::vector<SceneObject> objects;
  std::vector<Vec3d> loads;            // constant force per node (empty: none)
  std::vector<ShapeTrigger> triggers;  // sorted by cycle
  std::vector<SceneTrap> traps;
  SceneOutput output;
  HandsSetup hands;
  std::uint64_t cycles = 1000;
  std::string backend = "cpu";
  int threads = 0;

  // The physical time of a cycle count: the time step of the overdamped dynamics, or the
  // units' cycle time; whether it is physical at all (else it is in cycles).
  double time_s(std::uint64_t cycle) const {
    return environment.overdamped() ? double(cycle) * environment.time_step
                                    : units.time_s(double(cycle));
  }
  bool physical_time() const { return environment.overdamped() || units.real_time; }
  // The rest lengths of an object's shape (an object of this scene); none where it has no such
  // shape.
  std::optional<std::vector<double>> shape(const SceneObject& o, const std::string& name) const;
};

// Told what heavy step of building a scene runs (calibration, k-means), for a terminal.
using SceneProgress = std::function<void(const std::string&)>;

// A scene file read and checked but not built: parsing only parses. Building it runs the
// calibrations and k-means it asks for; errors found then still name file, line and key.
class ParsedScene {
 public:
  struct Parts;
  explicit ParsedScene(std::unique_ptr<Parts> parts);
  ParsedScene(ParsedScene&&) noexcept;
  ~ParsedScene();
  Scene build(const SceneProgress& progress = {});

 private:
  std::unique_ptr<Parts> parts_;
};

// Parses a scene; `name` stands for the file in messages. Throws SceneError ("file:line:column:
// message") for a TOML syntax error, an unknown key (with the closest valid key, or the new
// name of a renamed one, or the object type it belongs to), a value of the wrong type, a
// missing value, or a value out of range.
ParsedScene read_scene(const std::string& text, const std::string& name);

// The largest scene file read (its text).
inline constexpr std::uintmax_t max_scene_bytes = std::uintmax_t(64) << 20;

// Reads and builds a scene (SceneError also for a file that cannot be read, is not a regular
// file or is larger than max_scene_bytes).
Scene load_scene(const std::filesystem::path& file, const SceneProgress& progress = {});
// The same from text (for tests); `name` stands for the file in messages.
Scene parse_scene(const std::string& text, const std::string& name);

}  // namespace tsg
