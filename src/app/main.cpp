// tsg: the command line of Tensegrity, one subcommand per user job.
#include <cstdio>
#include <exception>

#include "app/jobs.h"
#include "backends/registry.h"
#include "core/error.h"

int main(int argc, char** argv) {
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
  app.add_subcommand("backends", "List the backends in this build")->callback([] {
    for (const std::string& name : tsg::backend_names()) std::printf("%s\n", name.c_str());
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
