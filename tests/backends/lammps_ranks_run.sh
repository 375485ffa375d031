#!/usr/bin/env bash
# `mpirun -np 2 --hostfile H tsg run` with the lammps backend against one rank (ctest
# lammps_2_ranks_run):
# it succeeds, rank 0 alone writes the outputs (the same files as one rank, no temporaries left
# by another rank), and they agree: the observables exactly, the trajectory to the last digit
# it prints (1e-6 Angstrom; the two decompositions differ by round-off, ~1e-13 diameters).
#   lammps_ranks_run.sh TSG MPIEXEC SCENE
set -euo pipefail
tsg=$1 mpiexec=$2 scene=$3
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$tsg" run "$scene" --backend lammps --cycles 2000 --quiet --out "$out/one" >/dev/null
# The two ranks placed by a hostfile (this machine's two slots), as a run across machines is.
echo "localhost slots=2" >"$out/hosts"
"$mpiexec" --oversubscribe --hostfile "$out/hosts" -n 2 "$tsg" run "$scene" --backend lammps \
  --cycles 2000 --quiet --out "$out/two" --json "$out/two.json" >/dev/null
grep -q '"backend": "lammps"' "$out/two.json"
diff <(cd "$out/one" && ls -A) <(cd "$out/two" && ls -A)
name=$(basename "$scene" .toml)
cmp "$out/one/$name.csv" "$out/two/$name.csv"
paste -d ' ' "$out/one/$name.xyz" "$out/two/$name.xyz" | awk '
  { half = NF / 2
    for (i = 1; i <= half; ++i) {
      a = $i; b = $(i + half)
      if (a == b) continue
      if (a ~ /^-?[0-9.]+$/ && b ~ /^-?[0-9.]+$/ && (a - b <= 1.5e-6 && b - a <= 1.5e-6)) continue
      printf "line %d: %s against %s\n", NR, a, b; bad = 1 } }
  END { exit bad }'
echo "2 ranks agree with 1: $(wc -l <"$out/two/$name.xyz") trajectory lines"
