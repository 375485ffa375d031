// Molecules: reading PDB / mmCIF (plain and gzipped), filters, malformed files, k-means, and the
// atomic model's elasticity. 1JFF as shipped with the examples; our own fixtures besides.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <set>
#include <unistd.h>

#include "backends/cpu.h"
#include "core/error.h"
#include "core/simulation.h"
#include "measure/linear.h"
#include "measure/superpose.h"
#include "molecule/kmeans.h"
#include "molecule/molecule_model.h"

namespace tsg::test {
namespace {

const std::filesystem::path fixtures = TSG_FIXTURES_DIR;
const std::filesystem::path example_1jff = TSG_EXAMPLES_DIR "/data/1jff.pdb.gz";

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("tsg_mol_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << text;
  return dir / name;
}

TEST(Molecule, PdbMmcifAndGzipGiveTheSameAtoms) {
  const Molecule pdb = read_molecule((fixtures / "tubulin_fragment.pdb").string());
  const Molecule cif = read_molecule((fixtures / "tubulin_fragment.cif").string());
  const Molecule gz = read_molecule((fixtures / "tubulin_fragment.pdb.gz").string());
  ASSERT_EQ(pdb.atoms.size(), 56u);
  for (const Molecule* other : {&cif, &gz}) {
    ASSERT_EQ(other->atoms.size(), pdb.atoms.size());
    for (std::size_t i = 0; i < pdb.atoms.size(); ++i) {
      const Atom &a = pdb.atoms[i], &b = other->atoms[i];
      EXPECT_EQ(a.chain, b.chain);
      EXPECT_EQ(a.residue, b.residue);
      EXPECT_EQ(a.name, b.name);
      EXPECT_EQ(a.element, b.element);
      EXPECT_EQ(a.sequence, b.sequence);
      EXPECT_EQ(a.hetero, b.hetero);
      EXPECT_LT(norm(a.position - b.position), 1e-6);
      EXPECT_DOUBLE_EQ(a.b_factor, b.b_factor);
      EXPECT_DOUBLE_EQ(a.occupancy, b.occupancy);
    }
  }
  const MoleculeSummary s = summarise(pdb);
  EXPECT_EQ(s.chains, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(s.hetero_groups, (std::vector<std::string>{"MG", "ZN"}));
  EXPECT_DOUBLE_EQ(s.b_max, 100.0);  // the records where B = 100.00 starts a column late
}

TEST(Molecule, TheTubulinDimer1JFF) {
  const MoleculeSummary s = summarise(read_molecule(example_1jff.string()));
  EXPECT_EQ(s.atoms, 6702u);
  EXPECT_EQ(s.chains.size(), 2u);
  EXPECT_DOUBLE_EQ(s.b_min, 2.0);
  EXPECT_DOUBLE_EQ(s.b_max, 100.0);
  for (const char* ligand : {"GDP", "GTP", "TA1", "MG", "ZN"})  // TA1: taxol
    EXPECT_NE(std::find(s.hetero_groups.begin(), s.hetero_groups.end(), ligand),
              s.hetero_groups.end())
        << ligand;
}

TEST(Molecule, AltlocsHydrogensAndWatersByOption) {
  const std::string text =
      "ATOM      1  CA AGLY A   1       0.000   0.000   0.000  0.60 10.00           C\n"
      "ATOM      2  CA BGLY A   1       0.500   0.000   0.000  0.40 10.00           C\n"
      "ATOM      3  H   GLY A   1       1.000   0.000   0.000  1.00 10.00           H\n"
      "ATOM      4  N   GLY A   1       2.000   0.000   0.000  1.00 10.00           N\n"
      "HETATM    5  O   HOH A 101       5.000   0.000   0.000  1.00 30.00           O\n"
      "END\n";
  const auto file = write_temp("alt.pdb", text).string();
  const Molecule plain = read_molecule(file);
  EXPECT_EQ(plain.atoms.size(), 2u);  // CA (conformer A) and N
  EXPECT_EQ(plain.dropped_altloc, 1u);
  EXPECT_EQ(plain.dropped_hydrogens, 1u);
  EXPECT_EQ(plain.dropped_waters, 1u);
  EXPECT_DOUBLE_EQ(plain.atoms[0].position.x, 0.0);  // the first conformer is kept
  ReadOptions all;
  all.hydrogens = all.waters = true;
  EXPECT_EQ(read_molecule(file, all).atoms.size(), 4u);
  // An exact duplicate (same residue and name, no altloc) is counted as what it is.
  const std::string twice =
      "ATOM      1  CA  GLY A   1       0.000   0.000   0.000  1.00 10.00           C\n"
      "ATOM      2  CA  GLY A   1       0.000   0.000   0.000  1.00 10.00           C\n"
      "ATOM      3  N   GLY A   1       2.000   0.000   0.000  1.00 10.00           N\n";
  const Molecule dup = read_molecule(write_temp("dup.pdb", twice).string());
  EXPECT_EQ(dup.atoms.size(), 2u);
  EXPECT_EQ(dup.dropped_duplicates, 1u);
  EXPECT_EQ(dup.dropped_altloc, 0u);
}

TEST(Molecule, MalformedFilesGiveOneClearErrorEach) {
  const std::string good =
      "ATOM      1  CA  GLY A   1      11.104   6.134  -6.504  1.00 20.00           C\n";
  std::string garbage(400, '\0');
  std::mt19937 g(3);
  for (char& c : garbage) c = char(g() & 0xFF);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"truncated.pdb", good + "ATOM      2  CA  GLY A   2      11.104   6.1\n"},
      {"letters.pdb",
       good + "ATOM      2  CA  GLY A   2      11.1x4   6.134  -6.504  1.00 20.00           C\n"},
      {"empty.pdb", ""},
      {"garbage.pdb", garbage},
      {"notgzip.pdb.gz", "this is not gzip data"},
      {"noatoms.cif", "data_x\n_cell.length_a 10\n"},
      // Numbers gemmi reads but no structure has (the campaign of issue 19): refused, naming
      // the atom.
      {"nan.pdb",
       good + "ATOM      2  CA  GLY A   2         nan   6.134  -6.504  1.00 20.00           C\n"},
      {"inf_b.pdb",
       good + "ATOM      2  CA  GLY A   2      11.104   6.134  -6.504  1.00   inf           C\n"},
      {"far.pdb",
       good + "ATOM      2  CA  GLY A   2       1e308   6.134  -6.504  1.00 20.00           C\n"}};
  for (const auto& [name, text] : cases) {
    const auto file = write_temp(name, text).string();
    try {
      read_molecule(file);
      ADD_FAILURE() << name << " was accepted";
    } catch (const ParameterError& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
      std::printf("%s -> %s\n", name.c_str(), e.what());
      if (name == "nan.pdb" || name == "inf_b.pdb" || name == "far.pdb") {
        EXPECT_NE(std::string(e.what()).find("atom "), std::string::npos) << e.what();
      }
    }
  }
  EXPECT_THROW(read_molecule("/nonexistent/x.pdb"), ParameterError);
}

// The PDB fixture with one byte changed, deleted or duplicated, 300 times: each mutant reads
// (with finite coordinates) or gives one ParameterError naming the file (issue 19).
TEST(Molecule, MutatedFilesReadOrNameTheFile) {
  std::ifstream in(fixtures / "tubulin_fragment.pdb");
  const std::string original{std::istreambuf_iterator<char>(in), {}};
  const std::string bytes = "0123456789.-+e \nnaifATOMHETX";
  std::mt19937 rng(19);
  int refused = 0;
  for (int k = 0; k < 300; ++k) {
    std::string m = original;
    const std::size_t at = rng() % m.size();
    switch (k % 3) {
      case 0: m[at] = bytes[rng() % bytes.size()]; break;
      case 1: m.erase(at, 1 + rng() % 8); break;
      case 2: m.insert(at, m.substr(at, 1 + rng() % 80)); break;
    }
    const auto file = write_temp("mutant.pdb", m).string();
    try {
      const Molecule mol = read_molecule(file);
      for (const Atom& a : mol.atoms)
        ASSERT_TRUE(std::isfinite(a.position.x + a.position.y + a.position.z + a.b_factor));
    } catch (const ParameterError& e) {
      ++refused;
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    }
  }
  EXPECT_GT(refused, 10);
}

TEST(KMeans, RecoversKnownClustersDeterministically) {
  std::mt19937_64 g(5);
  std::normal_distribution<double> noise(0, 0.3);
  const Feature centres[3] = {{0, 0, 0, 0}, {10, 0, 0, 5}, {0, 10, 5, 0}};
  std::vector<Feature> points;
  std::vector<int> truth;
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < 200; ++i) {
      Feature f = centres[c];
      for (double& v : f) v += noise(g);
      points.push_back(f);
      truth.push_back(c);
    }
  const KMeansResult a = kmeans(points, 3, 42), b = kmeans(points, 3, 42);
  EXPECT_EQ(a.label, b.label);  // deterministic for a seed
  // Every true cluster maps to one label, and the labels differ between clusters.
  std::set<std::uint32_t> seen;
  for (int c = 0; c < 3; ++c) {
    std::set<std::uint32_t> labels;
    for (std::size_t i = 0; i < points.size(); ++i)
      if (truth[i] == c) labels.insert(a.label[i]);
    EXPECT_EQ(labels.size(), 1u);
    seen.insert(*labels.begin());
  }
  EXPECT_EQ(seen.size(), 3u);
  EXPECT_THROW(kmeans(points, 601, 1), ParameterError);
  EXPECT_THROW(kmeans(points, 0, 1), ParameterError);
}

TEST(KMeans, GrainMeanBIsTheMeanOfItsAtoms) {
  const Molecule m = read_molecule((fixtures / "tubulin_fragment.pdb").string());
  MoleculeModelParams p;
  p.grains = 4;
  const CoarseModel cm = coarse_grain(m, p);
  for (std::uint32_t g = 0; g < p.grains; ++g) {
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < m.atoms.size(); ++i)
      if (cm.grain_of_atom[i] == g) sum += m.atoms[i].b_factor, ++n;
    EXPECT_EQ(cm.grains[g].atoms, n);
    if (n) {
      EXPECT_NEAR(cm.grains[g].mean_b, sum / double(n), 1e-9);
    }
  }
  p.grains = 57;
  EXPECT_THROW(coarse_grain(m, p), ParameterError);
  System s;
  p.grains = 4;
  const ObjectNodes obj = add_coarse_model(s, cm, p, {}, 0);
  ASSERT_EQ(obj.b_factor.size(), 4u);
  EXPECT_DOUBLE_EQ(obj.b_factor[0], cm.grains[0].mean_b);
}

// The elastic network holds its shape: still when left alone, deformed by a trap pull (5 units
// away, stiffness 0.05, 2000 cycles), back after release. Shapes are compared after the best
// rigid superposition (the pull also moves and turns the molecule as a whole). "Back" means
// within 0.01 units (0.034 Angstrom) RMSD 4000 cycles after release, and within a fifth of the
// deformation (measured: 9 % for 1JFF, 14 % for the fragment; what is left relaxes slowly);
// the deformation itself must be at least 0.01 units, a thousand times the still state's.
void elasticity(const Molecule& m, std::uint32_t pulled_atom) {
  System s;
  const ObjectNodes obj = add_atomic_model(s, m, {}, {}, 0);
  EXPECT_LT(stiffest_mode(s), stability_limit(0.05));
  Environment env;
  Simulation sim(s, make_cpu_backend<float>(), env);
  sim.run(1000);
  const double still = superposed_rmsd(sim.state().position, s.nodes.position);
  const std::uint32_t atom = obj.particles[pulled_atom];
  const std::size_t trap = sim.add_trap(atom, s.nodes.position[atom] + Vec3d{5, 0, 0}, 0.05);
  sim.run(2000);
  const double pulled = superposed_rmsd(sim.state().position, s.nodes.position);
  sim.remove_trap(trap);
  sim.run(4000);
  const double back = superposed_rmsd(sim.state().position, s.nodes.position);
  std::printf(
      "%zu atoms: rmsd alone %.2e, pulled %.4f, 4000 cycles after release %.5f (units "
      "of 3.4 A)\n",
      m.atoms.size(), still, pulled, back);
  EXPECT_LT(still, 1e-5);  // float round-off only
  EXPECT_GT(pulled, 0.01);
  EXPECT_LT(back, 0.01);
  EXPECT_LT(back, 0.2 * pulled);
}

TEST(AtomicModel, ReturnsToShapeAfterAPull) {
  Molecule fragment = read_molecule((fixtures / "tubulin_fragment.pdb").string());
  fragment.atoms.resize(40);  // the first 40 atoms of chain A: one connected piece
  elasticity(fragment, 20);
}

TEST(AtomicModel, TheWholeDimerReturnsToShapeAfterAPull) {
  elasticity(read_molecule(example_1jff.string()), 6000);
}

}  // namespace
}  // namespace tsg::test
