#!/usr/bin/env bash
# The cuda backend's checks on a machine with a GPU, in one go: configure and build with CUDA,
# run the GPU tests (the backend suites on cuda, the device-vs-host bit test, the bend agreement
# with cpu), bench the swarm scenes and generated swarms of 10^6 and 10^7 nodes (graph rate),
# then the same on the swarms with per-kernel times (TSG_CUDA_PROFILE=1), and print the GPU.
#
# Through the device tool (it runs in the repository root and brings back what is under $OUT):
#   run(command="bash tools/gpu_check.sh", timeout_s=480)
# It needs about 6 minutes on an H100 (build about 4 on 16 cores, bench about 2); that leaves
# room for one rerun in a 15-minute lease. Results: $OUT/bench.json (graph replay),
# $OUT/bench_cpu.json (cpu on the same machine), $OUT/bench_profile_*.json (per-kernel times,
# bandwidth), $OUT/tests.log, $OUT/gpu.txt.
set -euo pipefail
OUT="${OUT:-/tmp/tsg_gpu_check}"
mkdir -p "$OUT"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.memory --format=csv | tee "$OUT/gpu.txt"

build=build/gpu
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CUDA_COMPILER="${CUDACXX:-/usr/local/cuda/bin/nvcc}" 2>&1 | tail -n 3
grep -q "TSG_HAVE_CUDA\|cuda.cu" "$build/build.ninja" || { echo "cuda backend not configured" >&2; exit 1; }
cmake --build "$build" -j "$(nproc)" --target tsg tsg_backend_tests tsg_measure_tests

export OMP_WAIT_POLICY=passive
{
  "$build/tests/tsg_backend_tests" --gtest_filter='*cuda*:*Cuda*'
  "$build/tests/tsg_measure_tests" --gtest_filter='Bend.CudaAgreesWithCpuWithinHalfAPercent'
} 2>&1 | tee "$OUT/tests.log" | grep -E "^\[  (PASSED|FAILED|SKIPPED)|OK \]|FAILED|max deviation|EI_sim" || true

"$build/src/app/tsg" bench --backend cuda --swarm-nodes 1e6,1e7 --min-time 2 \
  --json "$OUT/bench.json"
# The cpu figures of the swarm scenes on this machine's cores, for the ratio.
"$build/src/app/tsg" bench --backend cpu --case mt_swarm --json "$OUT/bench_cpu.json"
# Per-kernel times and bandwidth (no graphs): the swarm scenes and the generated swarms.
for prefix in mt_swarm swarm_; do
  TSG_CUDA_PROFILE=1 "$build/src/app/tsg" bench --backend cuda --swarm-nodes 1e6,1e7 \
    --case "$prefix" --min-time 0.5 --json "$OUT/bench_profile_$prefix.json"
done
grep -q "TSG_HAVE_CUDA\|cuda.cu" "$build/build.ninja" || { echo "cuda backend not configured" >&2; exit 1; }
cmake --build "$build" -j "$(nproc)" --target tsg tsg_backend_tests tsg_measure_tests

export OMP_WAIT_POLICY=passive
{
  "$build/tests/tsg_backend_tests" --gtest_filter='*cuda*:*Cuda*'
  "$build/tests/tsg_measure_tests" --gtest_filter='Bend.CudaAgreesWithCpuWithinHalfAPercent'
} 2>&1 | tee "$OUT/tests.log" | grep -E "^\[  (PASSED|FAILED|SKIPPED)|OK \]|FAILED|max deviation|EI_sim" || true

"$build/src/app/tsg" bench --backend cuda --swarm-nodes 1e6,1e7 --min-time 2 \
  --json "$OUT/bench.json"
# The cpu figures of the same cases on this machine's 16 cores, for the ratio.
"$build/src/app/tsg" bench --backend cpu --cases mt_swarm_128,mt_swarm_512,chains_1e6 \
  --json "$OUT/bench_cpu.json"
TSG_CUDA_PROFILE=1 "$build/src/app/tsg" bench --backend cuda --swarm-nodes 1e6,1e7 \
  --cases mt_swarm_128,mt_swarm_512,swarm_1000000,swarm_10000000 --min-time 0.5 \
  --json "$OUT/bench_profile.json"
grep -q '\[  FAILED  \]' "$OUT/tests.log" && { echo "some GPU tests failed: $OUT/tests.log" >&2; exit 1; }
echo "done: $OUT"
