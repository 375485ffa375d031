// The trajectory formats as their definitions say (extended XYZ, CHARMM DCD's records, PSF and
// PDB columns), and nothing appears before commit. The field's own readers (ASE, MDAnalysis)
// read them in tests/outputs/test_readers.py.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/trajectory.h"

namespace tsg::test {
namespace {

struct Files {
  std::filesystem::path dir;
  explicit Files(const char* name) : dir(std::filesystem::temp_directory_path() / name) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  ~Files() { std::filesystem::remove_all(dir); }
  std::string operator/(const char* f) const { return (dir / f).string(); }
};

// A particle and an anchor 24 nm apart in scale, joined by a spring; 10 A per unit.
struct Pair {
  System system;
  Topology topology;
  Pair() {
    system.nodes.add(NodeKind::particle, {1, 2, 3}, 0.5, 0);
    system.nodes.add(NodeKind::anchor, {-1.5, 0, 2.25}, 0.0, 1);
    system.add_spring(0, 1, 0.1);
    topology.names = {{"C", "P", "TEN", "A"}, {"X", "A", "TEN", "A"}};
    topology.name_of = {0, 1};
    topology.residue_number = {1, 1};
    topology.angstrom_per_unit = 10;
    topology.ps_per_cycle = 2.5;
    topology.physical_time = true;
    topology.box_origin = {-30, -10, 10};
    topology.box_size = {50, 40, 30};
  }
  NodeState state() const { return {system.nodes.position, system.nodes.velocity}; }
};

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(XyzTrajectory, FramesInAngstromWithSpeciesTimeAndBoxAppearOnlyAtCommit) {
  const Files f("tsg_xyz_test");
  Pair p;
  NodeState st = p.state();
  {
    auto t = open_trajectory(f / "t.xyz", p.topology, 10, 0);
    t->frame(p.system, st, 0);
    st.position[0].x = 4.5;
    t->frame(p.system, st, 10);
    EXPECT_FALSE(std::filesystem::exists(f / "t.xyz"));
    EXPECT_EQ(t->frames(), 2u);
    t->commit();
  }
  std::istringstream in(read(f / "t.xyz"));
  int frames = 0;
  for (std::string count; std::getline(in, count);) {
    ASSERT_EQ(std::stoi(count), 2);
    std::string comment;
    std::getline(in, comment);
    for (const std::string& want :
         {std::string("Properties=species:S:1:pos:R:3:radius:R:1:object:I:1"),
          std::string("Lattice=\"50.000000 0 0 0 40.000000 0 0 0 30.000000\""),
          std::string("Origin=\"-30.000000 -10.000000 10.000000\""), std::string("pbc=\"F F F\""),
          "Time=" + std::to_string(frames * 25), "cycle=" + std::to_string(frames * 10),
          std::string("time_unit=ps"), std::string("particle=C anchor=X")})
      EXPECT_NE(comment.find(want), std::string::npos) << want << " in " << comment;
    for (int i = 0; i < 2; ++i) {
      std::string line;
      std::getline(in, line);
      std::istringstream l(line);
      std::string species;
      double x, y, z, r;
      unsigned object;
      ASSERT_TRUE(l >> species >> x >> y >> z >> r >> object) << line;
      EXPECT_EQ(species, i == 0 ? "C" : "X");
      EXPECT_DOUBLE_EQ(x, i == 0 ? (frames ? 45.0 : 10.0) : -15.0);
      EXPECT_DOUBLE_EQ(z, i == 0 ? 30.0 : 22.5);
      EXPECT_DOUBLE_EQ(r, i == 0 ? 5.0 : 0.0);
      EXPECT_EQ(object, unsigned(i));
    }
    ++frames;
  }
  EXPECT_EQ(frames, 2);
}

TEST(XyzTrajectory, AbandonedTrajectoryLeavesNothing) {
  const Files f("tsg_xyz_abandon");
  {
    Pair p;
    auto t = open_trajectory(f / "t.xyz", p.topology, 1, 0);
    t->frame(p.system, p.state(), 0);
  }
  EXPECT_TRUE(std::filesystem::is_empty(f.dir));
}

template <class T>
T at(const std::string& bytes, std::size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof v);
  return v;
}

// CHARMM's layout: an 84-byte control record ("CORD", frame count, first step, steps between
// frames, the time step in AKMA units as a float, a unit cell flag, version 24), two 80-column
// titles, the atom count, then per frame a 48-byte unit cell and the x, y and z records.
TEST(DcdTrajectory, RecordsAsCharmmWritesThemWithTheFrameCountKeptUpToDate) {
  const Files f("tsg_dcd_test");
  Pair p;
  NodeState st = p.state();
  auto t = open_trajectory(f / "t.dcd", p.topology, 10, 20);
  EXPECT_FALSE(t->takes(10));
  EXPECT_FALSE(t->takes(25));
  EXPECT_TRUE(t->takes(20));
  EXPECT_TRUE(t->takes(40));
  t->frame(p.system, st, 20);
  t->publish();  // under its name, whole, with one frame counted
  std::string b = read(f / "t.dcd");
  constexpr std::size_t header = 92 + 172 + 12, frame = 56 + 3 * (2 * 4 + 8);
  ASSERT_EQ(b.size(), header + frame);
  EXPECT_EQ(at<std::int32_t>(b, 0), 84);
  EXPECT_EQ(b.substr(4, 4), "CORD");
  EXPECT_EQ(at<std::int32_t>(b, 8), 1);    // frames
  EXPECT_EQ(at<std::int32_t>(b, 12), 20);  // first step
  EXPECT_EQ(at<std::int32_t>(b, 16), 10);  // steps between frames
  EXPECT_FLOAT_EQ(at<float>(b, 8 + 9 * 4), float(2.5 / 0.04888821));
  EXPECT_EQ(at<std::int32_t>(b, 8 + 10 * 4), 1);
  EXPECT_EQ(at<std::int32_t>(b, 8 + 19 * 4), 24);
  EXPECT_EQ(at<std::int32_t>(b, 88), 84);
  EXPECT_EQ(at<std::int32_t>(b, 92), 164);
  EXPECT_EQ(at<std::int32_t>(b, 96), 2);
  EXPECT_EQ(b.substr(100, 7), "REMARKS");
  EXPECT_EQ(at<std::int32_t>(b, 264), 4);
  EXPECT_EQ(at<std::int32_t>(b, 268), 2);  // atoms
  EXPECT_EQ(at<std::int32_t>(b, header), 48);
  EXPECT_DOUBLE_EQ(at<double>(b, header + 4), 50.0);           // A
  EXPECT_DOUBLE_EQ(at<double>(b, header + 4 + 16), 40.0);      // B
  EXPECT_DOUBLE_EQ(at<double>(b, header + 4 + 40), 30.0);      // C
  EXPECT_EQ(at<std::int32_t>(b, header + 56), 8);              // x record of 2 floats
  EXPECT_FLOAT_EQ(at<float>(b, header + 60), 10.0f);           // particle x
  EXPECT_FLOAT_EQ(at<float>(b, header + 64), -15.0f);          // anchor x
  EXPECT_FLOAT_EQ(at<float>(b, header + 56 + 32 + 4), 30.0f);  // particle z

  st.position[0].x = 4.5;
  t->frame(p.system, st, 30);
  t->commit();
  b = read(f / "t.dcd");
  ASSERT_EQ(b.size(), header + 2 * frame);
  EXPECT_EQ(at<std::int32_t>(b, 8), 2);
  EXPECT_EQ(at<std::int32_t>(b, 20), 30);  // the last step
  EXPECT_FLOAT_EQ(at<float>(b, header + frame + 60), 45.0f);
}

TEST(DcdTrajectory, AResumedFileGoesOnAfterItsKeptFrames) {
  const Files f("tsg_dcd_resume");
  Pair p;
  std::uint64_t bytes = 0;
  {
    auto t = open_trajectory(f / "t.dcd", p.topology, 5, 0);
    t->frame(p.system, p.state(), 0);
    t->frame(p.system, p.state(), 5);
    bytes = t->size();
    t->frame(p.system, p.state(), 10);  // after the checkpoint: dropped on resume
    t->commit();
  }
  const KeptFrames kept{bytes, 2};
  auto t = open_trajectory(f / "t.dcd", p.topology, 5, 0, &kept);
  NodeState st = p.state();
  st.position[1].y = 7;
  t->frame(p.system, st, 10);
  t->commit();
  const std::string b = read(f / "t.dcd");
  EXPECT_EQ(b.size(), bytes + 56 + 3 * 16);
  EXPECT_EQ(at<std::int32_t>(b, 8), 3);
  EXPECT_FLOAT_EQ(at<float>(b, bytes + 56 + 16 + 8), 70.0f);  // the anchor's new y
}

TEST(Topology, PsfPdbAndLammpsDataCarryNamesBondsMassesAndTheBox) {
  const Files f("tsg_topology_test");
  Pair p;
  p.topology.mass_amu = 3.9e6;
  const auto written = write_topology_files(f / "t.xyz", p.system, p.topology);
  ASSERT_EQ(written.size(), 3u);
  const std::string psf = read(f / "t.psf");
  EXPECT_EQ(psf.rfind("PSF EXT NAMD\n", 0), 0u);
  std::istringstream in(psf.substr(psf.find("!NATOM")));
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  std::istringstream atom(line);
  std::string id, seg, resid, resname, name, type;
  double charge, mass;
  ASSERT_TRUE(atom >> id >> seg >> resid >> resname >> name >> type >> charge >> mass) << line;
  EXPECT_EQ(seg + resid + resname + name + type, "O01TENPC");
  EXPECT_DOUBLE_EQ(mass, 3.9e6);
  EXPECT_NE(psf.find("         1 !NBOND: bonds\n         1         2\n"), std::string::npos) << psf;

  const std::string pdb = read(f / "t.pdb");
  EXPECT_NE(pdb.find("CRYST1   50.000   40.000   30.000  90.00  90.00  90.00 P 1"),
            std::string::npos);
  // Columns: name 13-16, residue 18-20, chain 22, x 31-38, element 77-78.
  const std::string first = pdb.substr(pdb.find("ATOM      1"), 81);
  EXPECT_EQ(first.substr(12, 4), " P  ");
  EXPECT_EQ(first.substr(17, 3), "TEN");
  EXPECT_EQ(first.substr(21, 1), "A");
  EXPECT_EQ(first.substr(30, 8), "  10.000");
  EXPECT_EQ(first.substr(76, 2), " C");
  EXPECT_NE(pdb.find("CONECT    1    2\nCONECT    2    1\n"), std::string::npos);

  const std::string data = read(f / "t.data");
  for (const char* want : {"\n2 atoms\n1 bonds\n2 atom types\n1 bond types\n",
                           "\n-30.000000 20.000000 xlo xhi\n", "\n1 3900000 # C\n2 3900000 # X\n",
                           "Atoms # full\n\n1 1 1 0 10.000000 20.000000 30.000000\n"
                           "2 2 2 0 -15.000000 0.000000 22.500000\n",
                           "Bonds\n\n1 1 1 2\n"})
    EXPECT_NE(data.find(want), std::string::npos) << want << " in\n" << data;
}

TEST(Topology, APdbIsNotWrittenWhereItsColumnsCannotHoldTheScene) {
  const Files f("tsg_topology_far");
  Pair p;
  p.system.nodes.position[0].x = 1000;  // 10,000 Angstrom: beyond the x column
  EXPECT_FALSE(write_pdb(f / "t.pdb", p.system, p.topology, p.system.nodes.position));
  EXPECT_FALSE(std::filesystem::exists(f / "t.pdb"));
  EXPECT_EQ(write_topology_files(f / "t.dcd", p.system, p.topology).size(), 2u);  // PSF, data
}

}  // namespace
}  // namespace tsg::test
