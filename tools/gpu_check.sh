#!/usr/bin/env bash
# The cuda backend's checks on a machine with a GPU, in one go: configure and build with CUDA,
# run the GPU tests (the backend suites on cuda, the device-vs-host bit test, the bend agreement
# with cpu), bench everything on cuda with generated swarms of 10^6 and 10^7 nodes (graph
# replay), the swarm scenes on cpu on the same machine, then the swarms again with per-kernel
# times (TSG_CUDA_PROFILE=1), and print the GPU.
#
# Through the device tool (it runs in the repository root and brings back what is under $OUT):
#   run(command="bash tools/gpu_check.sh", timeout_s=480)
# Expected about 6 minutes on an H100 machine (build about 3 on 16 cores, tests and benches about
# 3); that leaves room for one rerun in a 15-minute lease. Results: $OUT/gpu.txt,
# $OUT/tests.log, $OUT/bench.json (cuda), $OUT/bench_cpu.json (cpu, same machine),
# $OUT/bench_profile_mt_swarm.json and $OUT/bench_profile_swarm_.json (per-kernel times and
# bandwidth). Exits non-zero when a GPU test fails (the benches still run first).
set -euo pipefail
OUT="${OUT:-/tmp/tsg_gpu_check}"
mkdir -p "$OUT"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.memory --format=csv \
  | tee "$OUT/gpu.txt"

build=build/gpu
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CUDA_COMPILER="${CUDACXX:-/usr/local/cuda/bin/nvcc}" | grep "cuda backend"
grep -q "cuda.cu" "$build/build.ninja" || { echo "cuda backend not configured" >&2; exit 1; }
cmake --build "$build" -j "$(nproc)" --target tsg tsg_backend_tests tsg_measure_tests
tsg="$build/src/app/tsg"
"$tsg" backends

export OMP_WAIT_POLICY=passive
{
  "$build/tests/tsg_backend_tests" --gtest_filter='*cuda*:*Cuda*' || true
  "$build/tests/tsg_measure_tests" --gtest_filter='Bend.CudaAgreesWithCpuWithinHalfAPercent' || true
} > "$OUT/tests.log" 2>&1
grep -E "^\[  (PASSED|FAILED|SKIPPED) |max deviation|EI_sim" "$OUT/tests.log" || true

"$tsg" bench --backend cuda --swarm-nodes 1e6,1e7 --min-time 2 --json "$OUT/bench.json"
"$tsg" bench --backend cpu --case mt_swarm --json "$OUT/bench_cpu.json"
TSG_CUDA_PROFILE=1 "$tsg" bench --backend cuda --case mt_swarm --min-time 0.5 \
  --json "$OUT/bench_profile_mt_swarm.json"
TSG_CUDA_PROFILE=1 "$tsg" bench --backend cuda --case swarm_ --swarm-nodes 1e6,1e7 --min-time 0.5 \
  --json "$OUT/bench_profile_swarm_.json"

if grep -q '^\[  FAILED  \]' "$OUT/tests.log"; then
  echo "some GPU tests failed: see $OUT/tests.log" >&2
  exit 1
fi
echo "done: $OUT"
