// The figures of the lab's jobs (--plot FILE.png|.svg, the validation report): drawn by the
// plotting script src/plot/tsg_plot.py (Python with Debian's python3-matplotlib) from the job's
// JSON document. The C++ draws nothing itself (docs/architecture.md, "How to add a plot").
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace tsg {

// Adds --plot FILE to a job ("Draw <what> into this file (.png or .svg)"), the suffix checked.
void add_plot_option(CLI::App* cmd, std::string& file, const std::string& what);

// Draws the plot `kind` (a function of tsg_plot.py) from `doc` into `figure` (PNG or SVG by its
// suffix; written under a temporary name and renamed). The script reads `json_file` when the
// job wrote its document there (not empty, not "-"), else a temporary copy beside the figure,
// removed afterwards; `options` go to the script after its three arguments. Call it after the
// job's JSON and CSV are written: when Python or matplotlib is missing it throws an error naming
// Debian's python3-matplotlib, and keeps the document beside the figure (FIGURE's stem + .json)
// when it had no file of its own, so that nothing measured is lost.
void draw_plot(const std::string& kind, const nlohmann::json& doc, const std::string& figure,
               const std::string& json_file = "", const std::vector<std::string>& options = {});

// Where the plotting script is: next to the tsg executable (the build tree), in
// ../share/tensegrity beside it (an installed tsg), or in the install prefix configured at build
// time. Throws naming the places looked at when it is in none.
std::filesystem::path plot_script();

}  // namespace tsg
