// tsg bench: engine throughput on chain swarms, written as JSON.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/jobs.h"
#include "app/machine.h"
#include "backends/registry.h"
#include "core/simulation.h"
#include "io/atomic_file.h"
#include "model/chain_swarm.h"

namespace tsg {
namespace {

struct BenchCase {
  std::string name;
  ChainSwarmParams scene;
};

// Chains of 100 particles: three densities at 10^5 nodes (the cost per cycle should not depend
// on how many contacts occur), and 10^4 ... 10^6 nodes at one density (how cost grows).
std::vector<BenchCase> bench_cases(bool quick) {
  const std::uint32_t len = quick ? 10 : 100;
  const std::uint32_t base = quick ? 100 : 1000;
  auto chains = [&](std::uint32_t n, double density) {
    ChainSwarmParams p;
    p.chains = n;
    p.length = len;
    p.density = density;
    return p;
  };
  return {{"chains_dilute", chains(base, 0.01)},
          {"chains_medium", chains(base, 0.1)},
          {"chains_dense", chains(base, 0.5)},
          {"chains_1e4", chains(base / 10, 0.1)},
          {"chains_1e6", chains(base * 10, 0.1)}};
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

nlohmann::json run_case(const BenchCase& c, const std::string& backend, int threads,
                        double min_seconds) {
  Environment env;
  env.drag = 0.05;
  env.temperature = 1e-4;
  env.exclude_bonded_contacts = true;  // beads of a chain touch by construction
  System system = build_chain_swarm(c.scene);
  const std::size_t nodes = system.nodes.size(), springs = system.springs.size();
  Simulation sim(std::move(system), make_backend(backend, {threads}), env);
  sim.run(300);  // warm up: relax the overlaps of the random start, first-touch memory
  std::uint64_t cycles = 0, contacts = 0, capped = 0, builds = 0, batch = 5;
  const auto t0 = std::chrono::steady_clock::now();
  double wall = 0;
  while (wall < min_seconds) {
    const RunReport r = sim.run(batch);
    cycles += r.cycles;
    contacts += r.contacts;
    capped += r.capped_contacts;
    builds += r.neighbour_list_builds;
    wall = seconds_since(t0);
    batch *= 2;
  }
  const double cps = double(cycles) / wall;
  return {{"name", c.name},
          {"backend", backend},
          {"threads", threads},
          {"nodes", nodes},
          {"springs", springs},
          {"density", c.scene.density},
          {"contacts_per_cycle", double(contacts) / double(cycles)},
          {"capped_per_cycle", double(capped) / double(cycles)},
          {"neighbour_list_builds_per_cycle", double(builds) / double(cycles)},
          {"cycles", cycles},
          {"wall_s", wall},
          {"cycles_per_s", cps},
          {"node_cycles_per_s", cps * double(nodes)}};
}

}  // namespace

void add_bench_command(CLI::App& app) {
  struct Options {
    std::string json, backend = "cpu";
    int threads = 0;
    bool quick = false;
    double min_seconds = 1.0;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("bench", "Measure engine throughput on chain swarms");
  cmd->add_option("--json", opt->json, "Write results to this JSON file");
  cmd->add_option("--backend", opt->backend, "Backend to measure")->capture_default_str();
  cmd->add_option("--threads", opt->threads, "OpenMP threads (0: all cores)")
      ->capture_default_str();
  cmd->add_flag("--quick", opt->quick, "Tiny sizes and short runs (for tests)");
  cmd->add_option("--min-time", opt->min_seconds, "Seconds to time each case")
      ->capture_default_str();
  cmd->callback([opt] {
    const double min_seconds = opt->quick ? 0.01 : opt->min_seconds;
    nlohmann::json results = nlohmann::json::array();
    std::fprintf(stderr, "%-14s %9s %14s %18s %12s\n", "case", "nodes", "cycles/s",
                 "node-cycles/s", "contacts");
    for (const BenchCase& c : bench_cases(opt->quick)) {
      nlohmann::json r = run_case(c, opt->backend, opt->threads, min_seconds);
      std::fprintf(stderr, "%-14s %9zu %14.1f %18.3e %12.0f\n", c.name.c_str(),
                   r["nodes"].get<std::size_t>(), r["cycles_per_s"].get<double>(),
                   r["node_cycles_per_s"].get<double>(), r["contacts_per_cycle"].get<double>());
      results.push_back(std::move(r));
    }
    const nlohmann::json doc = {{"machine", machine_description()}, {"results", results}};
    if (!opt->json.empty()) {
      write_file_atomically(opt->json, doc.dump(2) + "\n");
      std::fprintf(stderr, "wrote %s\n", opt->json.c_str());
    } else {
      std::printf("%s\n", doc.dump(2).c_str());
    }
  });
}

}  // namespace tsg
