// Restart files and continued outputs: a restart file reads back exactly and a damaged one is
// refused by name; an output goes on after its first bytes; a dead process's temporary file is
// removed by the next writer.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/checkpoint.h"

namespace tsg::test {
namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(Checkpoint, ReadsBackExactlyAndRefusesDamage) {
  const auto file = std::filesystem::temp_directory_path() / "tsg_test.restart";
  Checkpoint c{"s.toml", 1234, 7, {}, {{"t.xyz", 99, 3}}};
  c.state.position = {{0.1, -2e-300, 3}, {1.0 / 3, 4, 5}};
  c.state.velocity = {{1e-7, 0, -0.0}, {7, 8, 9}};
  write_checkpoint(file.string(), c);
  const Checkpoint r = read_checkpoint(file.string());
  EXPECT_EQ(r.scene, "s.toml");
  EXPECT_EQ(r.cycle, 1234u);
  EXPECT_EQ(r.springs, 7u);
  ASSERT_EQ(r.state.position.size(), 2u);
  EXPECT_EQ(r.state.position[1].x, 1.0 / 3);  // bit for bit
  EXPECT_EQ(r.state.position[0].y, -2e-300);
  EXPECT_EQ(r.outputs.at(0).file, "t.xyz");
  EXPECT_EQ(r.outputs.at(0).bytes, 99u);
  EXPECT_EQ(r.outputs.at(0).frames, 3u);
  const std::string text = read(file);
  std::ofstream(file, std::ios::binary) << text.substr(0, text.size() - 8);  // cut short
  EXPECT_THROW(read_checkpoint(file.string()), ParameterError);
  std::ofstream(file) << "[run]\ncycles = 5\n";  // a scene, not a restart file
  try {
    read_checkpoint(file.string());
    ADD_FAILURE();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("not a restart file"), std::string::npos);
  }
  std::filesystem::remove(file);
}

TEST(AtomicOutput, GoesOnAfterTheBytesItKeeps) {
  const auto file = std::filesystem::temp_directory_path() / "tsg_test_goes_on.txt";
  write_file_atomically(file.string(), "one\ntwo\nthree\n");
  {
    AtomicOutput out(file.string(), 8);  // "one\ntwo\n"
    EXPECT_EQ(out.size(), 8u);
    out.write("2b\n");
    EXPECT_EQ(read(file), "one\ntwo\nthree\n");  // nothing changes before the commit
    out.publish();
    EXPECT_EQ(read(file), "one\ntwo\n2b\n");
    out.write("end\n");
    out.commit();
  }
  EXPECT_EQ(read(file), "one\ntwo\n2b\nend\n");
  EXPECT_THROW(AtomicOutput(file.string(), 1000), std::runtime_error);  // shorter than kept
  std::filesystem::remove(file);
}

TEST(AtomicOutput, RemovesTheTemporaryFileOfADeadProcess) {
  const auto dir = std::filesystem::temp_directory_path() / "tsg_test_stale";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto stale = dir / "out.xyz.tmp.999999999";  // no such process
  const auto alive = dir / ("out.xyz.tmp." + std::to_string(::getppid()));
  std::ofstream(stale) << "half a frame";
  std::ofstream(alive) << "another writer";
  write_file_atomically((dir / "out.xyz").string(), "x");
  EXPECT_FALSE(std::filesystem::exists(stale));
  EXPECT_TRUE(std::filesystem::exists(alive));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tsg::test
