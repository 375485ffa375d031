// tsg: the command line of Tensegrity, one subcommand per user job.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <new>

#include "app/jobs.h"
#include "backends/registry.h"
#include "core/error.h"

namespace {

// Every job but the benchmark shares the cores: the viewer's with the software renderer's
// threads (OpenMP threads that spin while waiting starve it; measured on 2 cores: 16 instead of
// 41 frames/s for the 128-filament swarm), the others with whatever else the machine runs
// (measured under load: `tsg run` 510 cycles/s waiting passively against 287 spinning; issue
// 19's campaign: two `haptics replay` at once took over 20 s spinning, 0.3 s alone). The benchmark
// measures a machine of its own and keeps spinning. The policy is read when the OpenMP runtime
// loads, so these jobs restart themselves with it unless the user chose one.
void passive_openmp_for_shared_cores(int argc, char** argv) {
  if (argc < 2 || std::getenv("OMP_WAIT_POLICY")) return;
  bool shared = std::strcmp(argv[1], "bench") != 0;
  if (!shared)  // bench --view
    for (int i = 2; i < argc; ++i) shared |= !std::strcmp(argv[i], "--view");
  if (!shared) return;
  ::setenv("OMP_WAIT_POLICY", "passive", 1);
  ::execv("/proc/self/exe", argv);  // returns only on failure: carry on as we are
}

bool is_subcommand(CLI::App& app, const char* name) {
  try {
    app.get_subcommand(name);
    return true;
  } catch (const CLI::OptionNotFound&) {
    return false;
  }
}

// CLI11 reads "-1" into an unsigned option as 2^64 - 1 (strtoull wraps it): every whole-number
// option of every job takes only digits, of a number that fits.
void refuse_wrapped_counts(CLI::App& app) {
  const CLI::Validator digits(
      [](std::string& v) -> std::string {
        if (v.empty() || v.find_first_not_of("0123456789") != std::string::npos)
          return "must be a whole number >= 0, got '" + v + "'";
        errno = 0;
        std::strtoull(v.c_str(), nullptr, 10);
        if (errno == ERANGE) return "is larger than 2^64 - 1: '" + v + "'";
        return "";
      },
      "", "WHOLE");
  for (CLI::Option* o : app.get_options())
    if (o->get_type_name() == "UINT") o->check(digits);
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    refuse_wrapped_counts(*sub);
}

}  // namespace

int main(int argc, char** argv) {
  passive_openmp_for_shared_cores(argc, argv);
  // Under mpirun rank 0 runs the job; the other ranks serve its lammps backends (docs/mpi.md).
  if (const std::optional<int> status = tsg::join_ranks()) return *status;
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
  tsg::add_thermal_command(app);
  tsg::add_vr_command(app);
  tsg::add_serve_command(app);
  app.add_subcommand("backends", "List the backends in this build")->callback([] {
    for (const std::string& name : tsg::backend_names()) {
      const std::string why = tsg::backend_unavailable(name);
      std::printf("%s%s\n", name.c_str(),
                  why.empty() ? "" : (" (unavailable: " + why + ")").c_str());
    }
  });
  refuse_wrapped_counts(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version end parsing too (status 0); every usage error exits with 2.
    if (e.get_exit_code() != 0 && argc > 1 && argv[1][0] != '-' && !is_subcommand(app, argv[1])) {
      std::fprintf(stderr, "tsg: unknown subcommand '%s' (tsg --help lists them)\n", argv[1]);
      return 2;
    }
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const tsg::RunStopped& stopped) {
    return stopped.status;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "tsg: error: out of memory: the job asked for more than this machine has "
                 "(a count or size far too large?)\n");
    return 2;
  } catch (const tsg::NumericalError& e) {
    std::fprintf(stderr, "tsg: error: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tsg: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
