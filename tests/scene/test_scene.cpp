// Scene files: every example parses and runs; malformed files give one clear error naming
// file, line and key; shape triggers fold a bar into an L and back.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include "backends/registry.h"
#include "core/error.h"
#include "core/units.h"
#include "measure/thermal.h"
#include "model/centre_line.h"
#include "scene/key_docs.h"
#include "scene/scene.h"
#include "scene/scene_text.h"
#include "scene/step_advice.h"
#include "session/scene_run.h"

namespace tsg::test {
namespace {

const char* minimal = R"(
[environment]
drag = 0.05

[[object]]
name = "mt"
n_sections = 2
section_length = 3
)";

TEST(Scene, MinimalSceneBuildsOneFilament) {
  const Scene s = parse_scene(minimal, "minimal.toml");
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].nodes.particles.size(), 6u);
  EXPECT_EQ(s.system.nodes.size(), 6u + 12u);
  EXPECT_EQ(s.cycles, 1000u);
  EXPECT_EQ(s.units.name, "simulation");
}

TEST(Scene, ErrorsNameFileLineAndKey) {
  // An unknown key, with the closest valid one suggested.
  std::string e = error_of("[environment]\ndragg = 0.1\n[[object]]\nname = \"a\"\n");
  EXPECT_NE(e.find("bad.toml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("'dragg'"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'drag'"), std::string::npos) << e;
  // A value of the wrong type.
  e = error_of("[environment]\ndrag = \"high\"\n[[object]]\nname = \"a\"\n");
  EXPECT_NE(e.find("bad.toml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("environment.drag: must be a number"), std::string::npos) << e;
  // Out of range, reported at the key's line by the engine's own check.
  e = error_of("[environment]\nseed = 3\ndrag = 1.5\n[[object]]\nname = \"a\"\n");
  EXPECT_NE(e.find("bad.toml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("environment.drag: must be in [0, 1), got 1.5"), std::string::npos) << e;
  // A missing value.
  e = error_of("[[object]]\ntype = \"tensegrity\"\n");
  EXPECT_NE(e.find("needs 'name'"), std::string::npos) << e;
  // A builder's refusal points at its key.
  e = error_of("[[object]]\nname = \"a\"\nn_sections = 3\nbridge = 3\n");
  EXPECT_NE(e.find("bad.toml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("bridge must be below n_sections"), std::string::npos) << e;
  // TOML syntax.
  e = error_of("[[object]\nname = 1\n");
  EXPECT_NE(e.find("bad.toml:1:"), std::string::npos) << e;
  // A trigger for a shape that does not exist.
  e = error_of(std::string(minimal) + "[[trigger]]\ncycle = 5\nobject = \"mt\"\nshape = \"L\"\n");
  EXPECT_NE(e.find("has no shape 'L'"), std::string::npos) << e;
  // A random placement that cannot fit.
  e = error_of(
      "[[object]]\nname = \"a\"\nplacement = \"random\"\ncount = 50\nbox_min = [0, 0, 0]\n"
      "box_max = [100, 3, 3]\n");
  EXPECT_NE(e.find("copies fit in the box"), std::string::npos) << e;
}

TEST(Scene, EveryKeyHasOneTypeAndOneMeaning) {
  // A key of another object type is refused, naming the type it belongs to.
  std::string e = error_of("[[object]]\nname = \"a\"\nhydrogens = true\n");
  EXPECT_NE(e.find("bad.toml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("a key of molecule objects; this object's type is tensegrity"),
            std::string::npos)
      << e;
  e = error_of("[[object]]\nname = \"a\"\nk_spring = 0.2\n");
  EXPECT_NE(e.find("this object's type is tensegrity"), std::string::npos) << e;
  e = error_of("[[object]]\nname = \"a\"\ntype = \"spring_compound\"\nk_ap = 0.2\n");
  EXPECT_NE(e.find("a key of tensegrity objects"), std::string::npos) << e;
  // A key that means nothing anywhere gets the closest key of this type.
  e = error_of("[[object]]\nname = \"a\"\nn_section = 3\n");
  EXPECT_NE(e.find("did you mean 'n_sections'"), std::string::npos) << e;
  // Keys that had two meanings are renamed; the old names say what to write instead.
  e = error_of("[[object]]\nname = \"a\"\nplacement = \"random\"\nseed = 3\n");
  EXPECT_NE(e.find("is now 'placement_seed'"), std::string::npos) << e;
  e = error_of("[[object]]\nname = \"a\"\nplacement = \"lattice\"\nspacing = [5, 5, 5]\n");
  EXPECT_NE(e.find("now 'lattice_spacing'"), std::string::npos) << e;
  e = error_of("[[object]]\nname = \"a\"\ntype = \"spring_compound\"\nk = 0.2\n");
  EXPECT_NE(e.find("is now 'k_spring'"), std::string::npos) << e;
  e = error_of("[[object]]\nname = \"a\"\ntype = \"molecule\"\nfile = \"x.pdb\"\nk = 6\n");
  EXPECT_NE(e.find("bad.toml:5:"), std::string::npos) << e;
  EXPECT_NE(e.find("is now 'grains'"), std::string::npos) << e;
  e = error_of(std::string(minimal) +
               "[[object]]\nname = \"b\"\n[[joint]]\na = \"mt\"\n"
               "b = \"b\"\nk = 0.1\n");
  EXPECT_NE(e.find("is now 'k_spring'"), std::string::npos) << e;
  // Ranges come from the parameter tables, reported at the key.
  e = error_of("[[object]]\nname = \"a\"\nk_pp = -1\n");
  EXPECT_NE(e.find("bad.toml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("object[0].k_pp: must be > 0, got -1"), std::string::npos) << e;
  e = error_of("[hands]\nframe_rate = 0\n[[object]]\nname = \"a\"\n");
  EXPECT_NE(e.find("hands.frame_rate: must be in (0, 10000]"), std::string::npos) << e;
}

TEST(Scene, ParsingOnlyParses) {
  // An unreachable rigidity and a molecule file that is not there are found when the scene is
  // built, not when it is read; the errors still name file, line and key.
  ParsedScene parsed = read_scene(
      "[units]\npreset = \"microtubule\"\n[[object]]\nname = \"a\"\n"
      "section_length = 10\nei = 1e-18\n",
      "later.toml");
  try {
    parsed.build();
    FAIL() << "built";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("later.toml:6:"), std::string::npos) << e.what();
  }
  ParsedScene molecule = read_scene(
      "[[object]]\nname = \"m\"\ntype = \"molecule\"\n"
      "file = \"/nonexistent.pdb\"\n",
      "m.toml");
  std::vector<std::string> told;
  try {
    molecule.build([&](const std::string& step) { told.push_back(step); });
    FAIL() << "built";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("m.toml:4:"), std::string::npos) << e.what();
  }
  // A calibration tells the progress callback what runs.
  told.clear();
  read_scene("[units]\npreset = \"microtubule\"\n[[object]]\nname = \"mt\"\nei = 1e-26\n",
             "ei.toml")
      .build([&](const std::string& step) { told.push_back(step); });
  ASSERT_EQ(told.size(), 1u);
  EXPECT_NE(told[0].find("calibrating"), std::string::npos) << told[0];
}

// docs/scenes.md shows the key tables exactly as the parameter tables give them.
TEST(Scene, TheDocumentedKeysAreTheTables) {
  const std::string doc = read(std::filesystem::path(TSG_DOCS_DIR) / "scenes.md");
  const std::string begin = "<!-- keys: generated by `tsg keys`; a test compares -->\n";
  const std::string end = "<!-- end of keys -->";
  const std::size_t from = doc.find(begin), to = doc.find(end);
  ASSERT_NE(from, std::string::npos) << "docs/scenes.md has no generated key tables";
  ASSERT_NE(to, std::string::npos);
  EXPECT_EQ(doc.substr(from + begin.size(), to - from - begin.size()), scene_key_tables())
      << "docs/scenes.md differs from the parameter tables: paste the output of `tsg keys`";
}

TEST(Scene, AnObjectMayAskForItsRigidity) {
  const Scene s = parse_scene(
      "[units]\npreset = \"microtubule\"\n[[object]]\nname = \"mt\"\n"
      "ei = 1e-26\n",
      "ei.toml");
  const ObjectNodes& mt = s.objects.at(0).nodes;
  EXPECT_EQ(mt.particles.size(), 100u);
  // The calibrated k_ap differs from the default and sits on the particles' anchor springs.
  double k_ap = 0;
  for (const Spring& sp : s.system.springs)
    if (sp.role_a == SpringRole::anchor_particle) k_ap = sp.k_a;
  EXPECT_GT(k_ap, 0.2);
  const std::string e = error_of(
      "[units]\npreset = \"microtubule\"\n[[object]]\nname = \"a\"\n"
      "section_length = 10\nei = 1e-18\n");
  EXPECT_NE(e.find("bad.toml:6:"), std::string::npos) << e;
  EXPECT_NE(e.find("outside what this formation reaches"), std::string::npos) << e;
}

TEST(Scene, MissingFileSaysWhich) {
  try {
    load_scene("/nonexistent/scene.toml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.toml"), std::string::npos);
  }
}

// Mutations of every example: each either parses or gives one SceneError whose message starts
// with the file name and a line number. Nothing else escapes and nothing crashes.
TEST(Scene, FuzzedExamplesGiveOneClearErrorEach) {
  std::mt19937 rng(12345);
  const std::vector<std::string> junk = {"\"text\"", "-3",          "1e400",      "[1, 2]",
                                         "true",     "{ a = 1 }",   "0",          "-1e-9",
                                         "nan",      "[[0, 0, 0]]", "99999999999"};
  int errors = 0, cases = 0;
  for (const auto& entry : std::filesystem::directory_iterator(examples)) {
    if (entry.path().extension() != ".toml") continue;
    std::vector<std::string> lines;
    std::stringstream in(read(entry.path()));
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    for (int k = 0; k < 60; ++k) {
      std::vector<std::string> m = lines;
      std::size_t i = rng() % m.size();
      while (m[i].find('=') == std::string::npos) i = (i + 1) % m.size();
      const std::string key = m[i].substr(0, m[i].find('='));
      switch (k % 4) {
        case 0: m[i] = key + "= " + junk[rng() % junk.size()]; break;  // wrong type or range
        case 1: m[i] = "x" + m[i]; break;                              // unknown key
        case 2: m.erase(m.begin() + std::ptrdiff_t(i)); break;         // missing value
        case 3: m[i] = key; break;                                     // syntax
      }
      std::string text;
      for (const std::string& l : m) text += l + "\n";
      // Keep fuzzed random placements small so that parsing stays fast.
      text = std::regex_replace(text, std::regex("count = 512"), "count = 8");
      text = std::regex_replace(text, std::regex("count = 128"), "count = 8");
      ++cases;
      try {
        parse_scene(text, "fuzz.toml");
      } catch (const SceneError& e) {
        ++errors;
        EXPECT_TRUE(std::regex_search(e.what(), std::regex("^fuzz\\.toml:[0-9]+:[0-9]+: ")))
            << e.what();
      }
    }
  }
  EXPECT_GT(cases, 300);
  EXPECT_GT(errors, cases / 2);
}

TEST(Scene, EveryExampleRunsShort) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(examples)) {
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().string());
    const Scene scene = load_scene(entry.path());
    SceneRun run(scene, make_backend(scene.backend));
    // An overdamped step (sparse solves) costs about a hundred of the thesis's cycles.
    const std::uint64_t cycles = scene.environment.overdamped() ? 5 : 200;
    const RunReport r = run.advance(cycles);
    EXPECT_EQ(r.cycles, cycles);
    ++count;
  }
  EXPECT_GE(count, 7);
}

TEST(Scene, MicrotubuleUnitsGiveTheThesisRigidity) {
  // SPEC section 4: EI_sim 81 637 <-> 3.7e-24 N m^2 and 353 027 <-> 16e-24 (3 digits given).
  const Units u = microtubule_units();
  EXPECT_NEAR(u.flexural_rigidity_si(81637) / 3.7e-24, 1.0, 2e-3);
  EXPECT_NEAR(u.flexural_rigidity_si(353027) / 16e-24, 1.0, 2e-3);
  EXPECT_NEAR(u.cycle_s, 44.44e-9, 0.01e-9);
}

// Root mean square of (spring length - rest length) over the object's springs for a shape.
double rms_strain(const Scene& scene, const SceneObject& obj, const NodeState& st,
                  const std::string& shape) {
  const std::vector<double> rest = scene.shape(obj, shape).value();
  double sum = 0;
  for (std::size_t i = 0; i < rest.size(); ++i) {
    const Spring& sp = scene.system.springs[obj.nodes.first_spring + i];
    const double e = norm(st.position[sp.b] - st.position[sp.a]) - rest[i];
    sum += e * e;
  }
  return std::sqrt(sum / double(rest.size()));
}

// The built shape ("initial") is read from the scene's system, not kept by each object (8
// bytes a spring of every copy of a placement otherwise); named shapes are the object's.
TEST(Scene, TheBuiltShapeIsTheSystemsOwn) {
  const Scene swarm = parse_scene(R"(
[[object]]
name = "bar"
type = "tensegrity"
n_sections = 2
section_length = 5
placement = "random"
count = 3
box_min = [0, 0, 0]
box_max = [60, 60, 60]
placement_seed = 3
)",
                                  "copies.toml");
  const Scene fold = load_scene(examples / "fold_l.toml");
  for (const Scene* s : {&swarm, &fold})
    for (const SceneObject& o : s->objects) {
      const std::vector<double> built = s->shape(o, "initial").value();
      ASSERT_EQ(built.size(), o.nodes.spring_count);
      for (std::size_t i = 0; i < built.size(); ++i)
        ASSERT_EQ(built[i], s->system.springs[o.nodes.first_spring + i].rest);
      EXPECT_FALSE(s->shape(o, "M"));
    }
  EXPECT_EQ(swarm.objects.size(), 3u);
  EXPECT_TRUE(swarm.objects[0].shapes.empty());
  EXPECT_EQ(swarm.objects[0].shape_names(), std::vector<std::string>{"initial"});
  const SceneObject& bar = fold.objects.at(0);
  EXPECT_EQ(bar.shape_names(), (std::vector<std::string>{"L", "initial"}));
  EXPECT_EQ(fold.shape(bar, "L").value(), bar.shapes.at("L"));
}

TEST(Scene, ShapeTransformationFoldsIntoTheLAndBack) {
  const Scene scene = load_scene(examples / "fold_l.toml");
  const SceneObject& bar = scene.objects.at(0);
  const std::vector<std::uint32_t>& p = bar.nodes.particles;
  auto arm_angle = [&](const NodeState& st) {  // between the first and the last 10 particles
    const Vec3d a = normalized(st.position[p[9]] - st.position[p[0]]);
    const Vec3d b = normalized(st.position[p[39]] - st.position[p[30]]);
    return std::acos(dot(a, b)) * 180.0 / 3.14159265358979323846;
  };
  SceneRun run(scene, make_backend("cpu"));
  const NodeState start = run.simulation().state();
  EXPECT_GT(rms_strain(scene, bar, start, "L"), 0.1);  // the shapes differ
  run.advance(12000);                                  // folds at 3000
  const NodeState folded = run.simulation().state();
  run.advance(8000);  // unfolds at 12000
  const NodeState back = run.simulation().state();
  std::printf(
      "fold: rms strain against the L %.2e (arms at %.2f deg); back: against the "
      "straight bar %.2e (arms at %.2f deg)\n",
      rms_strain(scene, bar, folded, "L"), arm_angle(folded),
      rms_strain(scene, bar, back, "initial"), arm_angle(back));
  // 1e-3 diameters rms: the shapes differ by 0.25 rms; 9000 cycles are several creep times of
  // this 40-particle bar, which settles within 2000 cycles (measured).
  EXPECT_LT(rms_strain(scene, bar, folded, "L"), 1e-3);
  // The arms of the L as built along the path of fold_l.toml (its rounded corner leaves them at
  // about 92 degrees), within 0.1 degree.
  const CentreLine l_path = CentreLine::path({{0, 0, 0}, {17, 0, 0}, {20, 3, 0}, {20, 25, 0}},
                                             true);
  const double l_angle = std::acos(dot(normalized(l_path.point(9) - l_path.point(0)),
                                       normalized(l_path.point(39) - l_path.point(30)))) *
                         180.0 / 3.14159265358979323846;
  EXPECT_NEAR(arm_angle(folded), l_angle, 0.1);
  EXPECT_LT(rms_strain(scene, bar, back, "initial"), 1e-3);
  EXPECT_NEAR(arm_angle(back), 0.0, 1.0);
}

// The overdamped dynamics warns where its step is too long for a free filament's thermal
// bending (docs/model.md: a sixth of the free first-mode time keeps Lp within 2 %), naming the
// filament; not where the step is shorter, nothing is thermal, the filament is clamped, or the
// dynamics is the thesis's.
std::string overdamped_scene(double time_step, double kelvin, const char* extra = "") {
  return std::string(R"(
[units]
preset = "microtubule"
[environment]
dynamics = "overdamped"
viscosity = 1e-3
temperature_kelvin = )") +
         std::to_string(kelvin) + "\ntime_step = " + number(time_step) + R"(
[[object]]
name = "free_one"
n_sections = 4
section_length = 5
)" + extra;
}

TEST(Scene, AnOverdampedStepTooLongForAFreeFilamentIsSaid) {
  const Scene probe = parse_scene(overdamped_scene(1e-6, 300), "probe.toml");
  const double tau =
      free_filament(probe.objects[0].params, probe.environment, probe.units).tau_free_s;
  ASSERT_GT(tau, 0);
  const std::string said = time_step_advice(parse_scene(overdamped_scene(tau / 3, 300), "a.toml"));
  EXPECT_NE(said.find("'free_one'"), std::string::npos) << said;
  EXPECT_NE(said.find("first-mode times"), std::string::npos) << said;
  EXPECT_EQ(time_step_advice(parse_scene(overdamped_scene(tau / 7, 300), "b.toml")), "");
  EXPECT_EQ(time_step_advice(parse_scene(overdamped_scene(tau / 3, 0), "c.toml")), "");
  EXPECT_EQ(time_step_advice(parse_scene(overdamped_scene(tau / 3, 300, "fix_anchor_sets = [0]\n"),
                                         "clamped.toml")),
            "");
  EXPECT_EQ(time_step_advice(parse_scene(minimal, "d.toml")), "");
  // With a Newton iteration a step, up to half the first-mode time (and the advice says so).
  EXPECT_NE(said.find("newton_iterations = 1"), std::string::npos) << said;
  const auto with_newton = [](double time_step) {
    std::string text = overdamped_scene(time_step, 300);
    return text.insert(text.find("[[object]]"), "newton_iterations = 1\n");
  };
  EXPECT_EQ(time_step_advice(parse_scene(with_newton(tau / 3), "e.toml")), "");
  EXPECT_NE(time_step_advice(parse_scene(with_newton(tau / 1.5), "f.toml")), "");
  // At implicitness 0.55 with an iteration, up to one first-mode time.
  const auto at_055 = [&](double time_step) {
    std::string text = with_newton(time_step);
    return text.insert(text.find("[[object]]"), "implicitness = 0.55\n");
  };
  EXPECT_EQ(time_step_advice(parse_scene(at_055(tau / 1.1), "g.toml")), "");
  EXPECT_NE(time_step_advice(parse_scene(at_055(tau * 1.1), "h.toml")), "");
}

}  // namespace
}  // namespace tsg::test
