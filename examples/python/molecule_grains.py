"""Read a tubulin fragment (PDB, public domain), summarise it and coarse-grain it into k-means
grains over position and B-factor, as a molecule object of a scene does.

    ./tsg python examples/python/molecule_grains.py --out out/python [--file 1jff.pdb]
"""

import argparse
import json
import pathlib

import tensegrity as t

here = pathlib.Path(__file__).resolve().parent
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="out/python", help="folder for the grains' JSON")
parser.add_argument("--file", default=str(here.parents[1] / "tests" / "fixtures" / "tubulin_fragment.pdb"))
parser.add_argument("--grains", type=int, default=8)
args = parser.parse_args()
out = pathlib.Path(args.out)
out.mkdir(parents=True, exist_ok=True)

molecule = t.read_molecule(args.file)
summary = t.summarise(molecule)
print(f"{args.file}: {summary['atoms']} atoms, {summary['residues']} residues, chains "
      f"{', '.join(summary['chains'])}; B from {summary['b_min']:.1f} to {summary['b_max']:.1f} "
      "A^2")
model = t.coarse_grain(molecule, t.MoleculeModelParams(grains=args.grains))
for k, g in enumerate(model["grains"]):
    print(f"grain {k}: {g['atoms']:4d} atoms, radius {g['radius']:.1f} A, mean B "
          f"{g['mean_b']:.1f} A^2")
print(f"{len(model['contacts'])} touching pairs")
(out / "grains.json").write_text(json.dumps(
    {"file": args.file, "grains": model["grains"], "contacts": model["contacts"]}, indent=2))
