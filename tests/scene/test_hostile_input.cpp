// What an outsider's mutation campaign threw at the scene reader (issue 19): far coordinates,
// overflowing counts, keys thousands of parts deep. Each is one clear error naming the place,
// never a hang, a crash or a bare std::bad_alloc; and every example mutated with such values
// either builds and runs two cycles or is refused that way.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include "backends/registry.h"
#include "core/error.h"
#include "scene/scene.h"
#include "scene/scene_text.h"
#include "session/scene_run.h"

namespace tsg::test {
namespace {

const std::string filament =
    "[[object]]\nname = \"f\"\ntype = \"tensegrity\"\nn_sections = 2\n"
    "section_length = 3\n";

TEST(HostileInput, FarCoordinatesAreRefusedAtTheirKey) {
  EXPECT_NE(error_of(filament + "origin = [1e308, 0, 0]\n").find("bad.toml:6:10: object[0].origin"),
            std::string::npos)
      << error_of(filament + "origin = [1e308, 0, 0]\n");
  EXPECT_NE(error_of(filament + "origin = [3.5e38, 0, 0]\n").find("from -1e+09 to 1e+09"),
            std::string::npos);
  EXPECT_NE(error_of(filament + "placement = \"random\"\ncount = 2\nbox_min = [0, 0, 0]\n"
                                "box_max = [1e308, 1e308, 1e308]\n")
                .find("box_max"),
            std::string::npos);
  EXPECT_NE(error_of(filament + "[hands]\norigin = [1e308, 0, 0]\n").find("origin"),
            std::string::npos);
  EXPECT_NE(error_of(filament + "[hands]\nframe_rate = inf\n").find("frame_rate"),
            std::string::npos);
  EXPECT_NE(error_of(filament + "[hands]\nframe_rate = 1e308\n").find("frame_rate"),
            std::string::npos);
  EXPECT_NE(error_of(filament + "[hands]\nscale = 1e308\n").find("scale"), std::string::npos);
}

TEST(HostileInput, AFilamentTooLargeForItsIndicesIsRefusedBeforeAnyAllocation) {
  const std::string e = error_of(
      "[[object]]\nname = \"f\"\ntype = \"tensegrity\"\nn_sections = 1000000\n"
      "section_length = 1000000\n");
  EXPECT_NE(e.find("nodes; a filament has at most"), std::string::npos) << e;
}

TEST(HostileInput, KeysThousandsOfPartsDeepAreRefusedNotRecursedInto) {
  std::string deep = "[t";
  for (int i = 0; i < 50000; ++i) deep += ".t";
  EXPECT_NE(error_of(deep + "]\n").find("bad.toml:1:"), std::string::npos);
  std::string dotted = "a";
  for (int i = 0; i < 50000; ++i) dotted += ".a";
  EXPECT_NE(error_of(dotted + " = 1\n").find("dotted parts"), std::string::npos);
  // Dots in values and strings are not key parts: a long path of numbers still reads.
  std::string values = filament + "path = [";
  for (int i = 0; i < 300; ++i)
    values.append("[").append(std::to_string(i)).append(".5, 0.5, 0.5], ");
  values += "[300.5, 0.5, 0.5]]\nplacement = \"path\"\n";
  EXPECT_EQ(error_of(values).find("dotted parts"), std::string::npos);
}

TEST(HostileInput, OutputsStayInTheOutputFolder) {
  const std::string e = error_of(filament + "[output]\ntrajectory = \"../../x.xyz\"\n");
  EXPECT_NE(e.find("bad.toml:7:14: output.trajectory"), std::string::npos) << e;
  EXPECT_NE(e.find("no '..'"), std::string::npos) << e;
  EXPECT_EQ(error_of(filament + "[output]\ntrajectory = \"runs/x.xyz\"\n"), "");
}

TEST(HostileInput, ANonRegularFileIsRefusedNotReadForEver) {
  const auto fifo = std::filesystem::temp_directory_path() / "tsg_hostile_fifo.toml";
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    load_scene(fifo);
    ADD_FAILURE() << "a FIFO was read";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos);
  }
  std::filesystem::remove(fifo);
  EXPECT_THROW(load_scene("/dev/zero"), SceneError);
}

// Every example, each number replaced in turn by a hostile one (30 mutants per file): parsed,
// built and run for two cycles, or refused by a ParameterError / SceneError (or a run stopped
// by a NumericalError naming its node). Anything else — another exception, a crash, a hang
// (ctest's timeout) — fails.
TEST(HostileInput, ExamplesMutatedWithExtremeValuesRunOrAreRefused) {
  std::mt19937 rng(20261215);
  const std::vector<std::string> hostile = {"1e308",      "-1e308", "3.5e38", "2147483648",
                                            "4294967296", "1e-308", "0",      "-1",
                                            "inf",        "-inf",   "nan",    "1e9"};
  int cases = 0, ran = 0;
  for (const auto& entry : std::filesystem::directory_iterator(examples)) {
    if (entry.path().extension() != ".toml") continue;
    const std::string original = read(entry.path());
    // The molecules' inputs have hostile tests of their own (tests/molecule); thirty builds of
    // 1JFF's 6702 atoms (or its k-means) per example would take minutes under ASan.
    if (original.find("type = \"molecule\"") != std::string::npos) continue;
    std::vector<std::string> lines;
    std::stringstream in(original);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    for (int k = 0; k < 30; ++k) {
      std::vector<std::string> m = lines;
      std::size_t i = rng() % m.size();
      for (std::size_t tries = 0;
           tries < m.size() && !std::regex_search(m[i], std::regex("=.*[0-9]")); ++tries)
        i = (i + 1) % m.size();
      // One number of the line (the first, or a component of a vector) becomes hostile.
      m[i] = std::regex_replace(m[i], std::regex("-?[0-9][0-9.e+-]*"),
                                hostile[rng() % hostile.size()],
                                std::regex_constants::format_first_only);
      std::string text;
      for (const std::string& l : m) text += l + "\n";
      text = std::regex_replace(text, std::regex("count = (512|128)"), "count = 4");
      ++cases;
      try {
        const Scene scene = parse_scene(text, "mutant.toml");
        if (scene.system.nodes.size() > 200000) continue;  // a large but valid scene: built
        SceneRun run(scene, make_backend("cpu", {1}));
        run.advance(2);
        ++ran;
      } catch (const ParameterError& e) {  // SceneError included
        EXPECT_GT(std::string(e.what()).size(), 10u);
      } catch (const NumericalError& e) {
        EXPECT_NE(std::string(e.what()).find("node"), std::string::npos);
      }
    }
  }
  EXPECT_GT(cases, 250);
  EXPECT_GT(ran, 10);  // the campaign also exercised runs, not only refusals
}

}  // namespace
}  // namespace tsg::test
