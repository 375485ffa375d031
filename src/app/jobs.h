// The tsg subcommands: each registers its options on the command line and runs one user job.
#pragma once

#include <CLI/CLI.hpp>

namespace tsg {

void add_demo_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_bend_command(CLI::App& app);
void add_pdb_command(CLI::App& app);         // pdb info, pdb coarse-grain
void add_report_command(CLI::App& app);      // report validation, report gallery
void add_gallery_command(CLI::App& report);  // report gallery (app/gallery.cpp)
void add_mechanics_commands(CLI::App& app);  // creep, calibrate, stability, sweep, fit
void add_haptics_command(CLI::App& app);     // haptics replay, haptics generate
void add_view_commands(CLI::App& app);       // view, render
void add_keys_command(CLI::App& app);
void add_thermal_command(CLI::App& app);  // the overdamped dynamics against physics
void add_vr_command(CLI::App& app);       // a scene in a headset (OpenXR)
void add_serve_command(CLI::App& app);    // a scene shared over the network (NanoVer)

// A job stopped by a signal after keeping its results: tsg exits with `status` (128 + the
// signal, as a shell reports a process the signal ended).
struct RunStopped {
  int status;
};

}  // namespace tsg
