"""Our trajectory and topology files as the field's own readers see them (docs/outputs.md):
Debian's ASE reads the extended XYZ, MDAnalysis the PSF with the DCD or the XYZ, and the PDB
with its CONECT records. Every frame, the counts, the positions (to float precision), the bonds,
the time and the box are checked against what `tsg run` says it wrote and against the source
structure of the molecule example."""
import gzip
import json
import os
import re
import subprocess
import tempfile
import unittest
import warnings

import numpy as np

warnings.simplefilter("ignore")  # MDAnalysis's deprecation notes on Python 3.11
import ase.io  # noqa: E402
import MDAnalysis as mda  # noqa: E402
from Bio.PDB import PDBParser  # noqa: E402

TSG = os.environ["TSG_BINARY"]
EXAMPLES = os.environ["TSG_EXAMPLES_DIR"]
AMU_KG = 1.66053906660e-27
CYCLE_PS = 4e-6 / 90 * 1e12  # the microtubule units' cycle (docs/model.md)


def scene(example, folder, **replace):
    """A copy of an example with some of its lines replaced, its data file made absolute."""
    with open(os.path.join(EXAMPLES, example)) as f:
        text = f.read()
    text = re.sub(r'file = "([^"]+)"', lambda m: 'file = "%s"' % os.path.join(EXAMPLES, m[1]),
                  text)
    for key, value in replace.items():
        text, n = re.subn(r"(?m)^%s = .*$" % key, "%s = %s" % (key, value), text)
        assert n == 1, key
    path = os.path.join(folder, "scene.toml")
    with open(path, "w") as f:
        f.write(text)
    return path


def run(path, out, *args):
    r = subprocess.run([TSG, "run", path, "--out", out, "--quiet", "--json", "-", *args],
                       check=True, capture_output=True, text=True)
    return json.loads(r.stdout)


def float_tolerance(x):
    """Two float32 roundings of coordinates as large as x's (XYZ text has 1e-6 A)."""
    return 2.0 * np.finfo(np.float32).eps * np.abs(x).max() + 1e-6


class Cantilever(unittest.TestCase):
    """The thesis's cantilever in microtubule units: 24 nm particles, 44.4 ns cycles."""

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        d = cls.dir.name
        common = dict(cycles=2500, trajectory_every=1000)
        cls.xyz = run(scene("cantilever.toml", d, trajectory='"c.xyz"', **common), d + "/x")
        cls.dcd = run(scene("cantilever.toml", d, trajectory='"c.dcd"', **common), d + "/d")
        cls.frames = ase.io.read(cls.xyz["trajectory"]["file"], index=":")

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def test_ase_reads_every_frame_with_elements_time_and_box(self):
        s = self.xyz
        self.assertEqual(len(self.frames), s["trajectory"]["frames"])
        self.assertEqual(len(self.frames), 4)  # cycles 0, 1000, 2000 and the last, 2500
        for atoms, cycle in zip(self.frames, [0, 1000, 2000, 2500]):
            self.assertEqual(len(atoms), s["nodes"])
            symbols = atoms.get_chemical_symbols()
            self.assertEqual(symbols.count("C"), s["particles"])
            self.assertEqual(symbols.count("X"), s["anchors"])
            self.assertEqual(atoms.info["cycle"], cycle)
            self.assertAlmostEqual(atoms.info["Time"] / (cycle * CYCLE_PS or 1), 1 if cycle else 0,
                                   places=7)
            self.assertEqual(atoms.info["time_unit"], "ps")
            self.assertFalse(atoms.pbc.any())
            origin = atoms.info["Origin"]
            inside = (atoms.positions >= origin) & (atoms.positions <= origin + atoms.cell.lengths())
            self.assertTrue(inside.all())
        # 10 sections of 10 particles of 24 nm along x: the filament is ~2.4 um = 24,000 A long.
        extent = np.ptp(self.frames[0].positions[:, 0])
        self.assertGreater(extent, 0.9 * 24000)
        self.assertLess(extent, 1.1 * 24000)
        radii = self.frames[0].arrays["radius"][np.array(symbols) == "C"]
        self.assertTrue(np.allclose(radii, 120.0))  # 12 nm

    def test_mdanalysis_reads_the_dcd_with_its_psf(self):
        s = self.dcd
        u = mda.Universe(s["trajectory"]["topology"][0], s["trajectory"]["file"])
        self.assertEqual(u.atoms.n_atoms, s["nodes"])
        self.assertEqual(len(u.bonds), s["springs"])
        # Evenly spaced frames only: 0, 1000, 2000 (the XYZ's last frame at 2500 is not one).
        self.assertEqual(u.trajectory.n_frames, s["trajectory"]["frames"])
        self.assertEqual(u.trajectory.n_frames, 3)
        self.assertAlmostEqual(u.trajectory.dt / (1000 * CYCLE_PS), 1, places=6)
        self.assertTrue(np.allclose(u.atoms.masses, 6.4761023597e-21 / AMU_KG, rtol=1e-6))
        for ts, atoms in zip(u.trajectory, self.frames):
            self.assertAlmostEqual(ts.time / (ts.frame * 1000 * CYCLE_PS or 1),
                                   1 if ts.frame else 0, places=6)
            self.assertLess(np.abs(ts.positions - atoms.positions).max(),
                            float_tolerance(atoms.positions))
            self.assertTrue(np.allclose(ts.dimensions[:3], atoms.cell.lengths(), rtol=1e-6))
            self.assertTrue(np.allclose(ts.dimensions[3:], 90))

    def test_mdanalysis_reads_the_xyz_with_its_psf(self):
        s = self.xyz
        u = mda.Universe(s["trajectory"]["topology"][0], s["trajectory"]["file"])
        self.assertEqual(u.trajectory.n_frames, len(self.frames))
        self.assertEqual(len(u.bonds), s["springs"])
        self.assertEqual(set(u.atoms.types), {"C", "X"})
        self.assertEqual(set(u.atoms.resnames), {"TEN"})
        for ts, atoms in zip(u.trajectory, self.frames):
            self.assertLess(np.abs(ts.positions - atoms.positions).max(),
                            float_tolerance(atoms.positions))

    def test_the_pdb_is_left_out_when_its_columns_cannot_hold_the_filament(self):
        # 24,000 A is beyond a PDB's 9999.999: the PSF and the LAMMPS data carry the bonds.
        self.assertEqual([os.path.basename(f) for f in self.xyz["trajectory"]["topology"]],
                         ["c.psf", "c.data"])

    def test_mdanalysis_reads_the_lammps_data_with_bonds_and_box(self):
        s = self.xyz
        data = [f for f in s["trajectory"]["topology"] if f.endswith(".data")][0]
        u = mda.Universe(data)  # atom_style full, MDAnalysis's default
        self.assertEqual(u.atoms.n_atoms, s["nodes"])
        self.assertEqual(len(u.bonds), s["springs"])
        first = self.frames[0]
        self.assertLess(np.abs(u.atoms.positions - first.positions).max(),
                        float_tolerance(first.positions))
        types = np.array(u.atoms.types)
        self.assertEqual((types == "1").sum(), s["particles"])  # C
        self.assertEqual((types == "2").sum(), s["anchors"])  # X
        self.assertTrue(np.allclose(u.dimensions[:3], first.cell.lengths(), rtol=1e-6))


class Tubulin(unittest.TestCase):
    """1JFF as an atomic model: the atoms keep their names, residues, chains and elements."""

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        d = cls.dir.name
        cls.summary = run(scene("tubulin_atomic.toml", d, cycles=20, trajectory_every=10), d + "/o")
        # The source read by Biopython (MDAnalysis refuses 1JFF's charge columns). What tsg
        # keeps (docs/molecules.md): no waters; 1JFF has no hydrogens or alternative locations.
        with gzip.open(os.path.join(EXAMPLES, "data", "1jff.pdb.gz"), "rt") as f:
            model = next(iter(PDBParser(QUIET=True).get_structure("1jff", f)))
        atoms = [a for a in model.get_atoms() if a.get_parent().get_resname() != "HOH"]
        cls.source = sorted(atoms, key=lambda a: a.get_serial_number())  # the file's order

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def topology(self, suffix):
        files = [f for f in self.summary["trajectory"]["topology"] if f.endswith(suffix)]
        self.assertEqual(len(files), 1)
        return files[0]

    def names(self):
        return [a.get_name() for a in self.source]

    def residue_numbers(self):
        return [a.get_parent().get_id()[1] for a in self.source]

    def test_the_pdb_has_the_atoms_of_the_source_and_a_conect_per_spring(self):
        u = mda.Universe(self.topology(".pdb"))
        src = self.source
        self.assertEqual(u.atoms.n_atoms, len(src))
        self.assertEqual(u.atoms.n_atoms, self.summary["particles"])
        self.assertEqual(list(u.atoms.names), self.names())
        self.assertEqual(list(u.atoms.resnames), [a.get_parent().get_resname() for a in src])
        self.assertEqual(list(u.atoms.resids), self.residue_numbers())
        self.assertEqual(list(u.atoms.chainIDs), [a.get_parent().get_parent().id for a in src])
        self.assertEqual([e.upper() for e in u.atoms.elements], [a.element for a in src])
        self.assertEqual(len(u.bonds), self.summary["springs"])
        # Centred on the origin, in Angstrom (PDB's 3 decimals).
        source = np.array([a.coord for a in src], dtype=float)
        centred = source - source.mean(axis=0)
        self.assertLess(np.abs(u.atoms.positions - centred).max(), 2e-3)

    def test_the_psf_and_the_xyz_carry_names_elements_and_cycles(self):
        u = mda.Universe(self.topology(".psf"), self.summary["trajectory"]["file"])
        self.assertEqual(list(u.atoms.names), self.names())
        self.assertEqual(list(u.atoms.resids), self.residue_numbers())
        self.assertEqual(len(u.bonds), self.summary["springs"])
        frames = ase.io.read(self.summary["trajectory"]["file"], index=":")
        self.assertEqual(len(frames), 3)
        self.assertEqual(u.trajectory.n_frames, 3)
        self.assertEqual(frames[0].get_chemical_symbols(),
                         [a.element.capitalize() for a in self.source])
        # The molecule units have no time scale: Time counts cycles, and says so.
        self.assertEqual([a.info["Time"] for a in frames], [0, 10, 20])
        self.assertEqual(frames[0].info["time_unit"], "cycle")


if __name__ == "__main__":
    unittest.main()
