// tsg: the command line of Tensegrity, one subcommand per user job.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>

#include "app/jobs.h"
#include "backends/registry.h"
#include "core/error.h"

namespace {

// The viewer's jobs share the cores between the simulation's OpenMP threads and the software
// renderer's threads: OpenMP threads that spin while waiting starve the renderer (measured on 2
// cores: 16 instead of 41 frames/s for the 128-filament swarm). The policy is read when the
// OpenMP runtime loads, so these jobs restart themselves with it unless the user chose one.
void passive_openmp_for_viewer_jobs(int argc, char** argv) {
  if (argc < 2 || std::getenv("OMP_WAIT_POLICY")) return;
  bool viewer = !std::strcmp(argv[1], "view") || !std::strcmp(argv[1], "render") ||
                !std::strcmp(argv[1], "demo");
  if (!std::strcmp(argv[1], "bench"))  // bench --view
    for (int i = 2; i < argc; ++i) viewer |= !std::strcmp(argv[i], "--view");
  if (!viewer) return;
  ::setenv("OMP_WAIT_POLICY", "passive", 1);
  ::execv("/proc/self/exe", argv);  // returns only on failure: carry on as we are
}

}  // namespace

int main(int argc, char** argv) {
  passive_openmp_for_viewer_jobs(argc, argv);
  CLI::App app{"Tensegrity: interactive simulation of large biomolecules as tensegrity objects",
               "tsg"};
  app.set_version_flag("--version", "tsg " TSG_VERSION);
  app.require_subcommand(1);
  tsg::add_demo_command(app);
  tsg::add_bench_command(app);
  tsg::add_run_command(app);
  tsg::add_bend_command(app);
  tsg::add_mechanics_commands(app);
  tsg::add_report_command(app);
  tsg::add_pdb_command(app);
  tsg::add_view_commands(app);
  tsg::add_haptics_command(app);
  tsg::add_keys_command(app);
  app.add_subcommand("backends", "List the backends in this build")->callback([] {
    for (const std::string& name : tsg::backend_names()) {
      const std::string why = tsg::backend_unavailable(name);
      std::printf("%s%s\n", name.c_str(), why.empty() ? "" : (" (unavailable: " + why + ")").c_str());
    }
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const tsg::NumericalError& e) {
    std::fprintf(stderr, "tsg: error: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tsg: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
