// The trajectory parses as extended XYZ (the reader here follows the format's definition, as
// VMD's xyz plugin and OVITO read it), and nothing appears before commit.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/xyz_trajectory.h"

namespace tsg::test {
namespace {

TEST(XyzTrajectory, FramesParseAndAppearOnlyAtCommit) {
  const auto dir = std::filesystem::temp_directory_path() / "tsg_xyz_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "t.xyz").string();
  std::filesystem::remove(path);
  System s;
  s.nodes.add(NodeKind::particle, {1, 2, 3}, 0.5, 0);
  s.nodes.add(NodeKind::anchor, {-1.5, 0, 2.25}, 0.0, 1);
  NodeState st{s.nodes.position, s.nodes.velocity};
  {
    XyzTrajectory t(path, 24e-9);
    t.frame(s, st, 0, 0.0);
    st.position[0].x = 4.5;
    t.frame(s, st, 10, 1e-6);
    EXPECT_FALSE(std::filesystem::exists(path));
    t.commit();
  }
  std::ifstream in(path);
  int frames = 0;
  for (std::string count; std::getline(in, count);) {
    ASSERT_EQ(std::stoi(count), 2);
    std::string comment;
    std::getline(in, comment);
    EXPECT_NE(comment.find("Properties=species:S:1:pos:R:3:radius:R:1:object:I:1"),
              std::string::npos);
    EXPECT_NE(comment.find("cycle=" + std::to_string(frames * 10)), std::string::npos);
    EXPECT_NE(comment.find("diameter_m=2.4e-08"), std::string::npos) << comment;
    for (int i = 0; i < 2; ++i) {
      std::string line;
      std::getline(in, line);
      std::istringstream f(line);
      std::string type;
      double x, y, z, r;
      unsigned object;
      ASSERT_TRUE(f >> type >> x >> y >> z >> r >> object) << line;
      EXPECT_EQ(type, i == 0 ? "P" : "A");
      EXPECT_DOUBLE_EQ(x, i == 0 ? (frames ? 4.5 : 1.0) : -1.5);
      EXPECT_DOUBLE_EQ(z, i == 0 ? 3.0 : 2.25);
      EXPECT_EQ(object, unsigned(i));
    }
    ++frames;
  }
  EXPECT_EQ(frames, 2);
  std::filesystem::remove_all(dir);
}

TEST(XyzTrajectory, AbandonedTrajectoryLeavesNothing) {
  const auto dir = std::filesystem::temp_directory_path() / "tsg_xyz_abandon";
  std::filesystem::create_directories(dir);
  {
    XyzTrajectory t((dir / "t.xyz").string(), 1.0);
    System s;
    s.nodes.add(NodeKind::particle, {}, 0.5);
    t.frame(s, {s.nodes.position, s.nodes.velocity}, 0, 0);
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tsg::test
