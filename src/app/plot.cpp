#include "app/plot.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "io/atomic_file.h"

extern char** environ;

namespace tsg {
namespace {

// Debian's interpreter (CMake compiles in /usr/bin/python3 where it exists), or TSG_PYTHON.
std::string python() {
  const char* chosen = std::getenv("TSG_PYTHON");
  return chosen && *chosen ? chosen : TSG_PYTHON3;
}

std::string missing_matplotlib(const std::string& figure) {
  return std::string("cannot draw ")
      .append(figure)
      .append(
          ": the plots need Python 3 with matplotlib; install Debian's package "
          "python3-matplotlib (apt install python3-matplotlib)");
}

// Runs the script; its exit status, or -1 (and `error` set) when the interpreter cannot start.
int run_script(const std::vector<std::string>& args, int& error) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  pid_t pid = 0;
  error = ::posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
  if (error != 0) return -1;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error("plot: cannot wait for the plotting script");
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

// tsg_plot.py's exit status when matplotlib cannot be imported (src/plot/tsg_plot.py).
constexpr int no_matplotlib_status = 4;

}  // namespace

void add_plot_option(CLI::App* cmd, std::string& file, const std::string& what) {
  const CLI::Validator figure_suffix(
      [](std::string& v) -> std::string {
        const std::string suffix = std::filesystem::path(v).extension().string();
        if (suffix == ".png" || suffix == ".svg") return "";
        return std::string("must end in .png or .svg, got '").append(v).append("'");
      },
      "", "FILE.png|.svg");
  cmd->add_option("--plot", file, "Draw " + what + " into this file (.png or .svg; matplotlib)")
      ->check(figure_suffix);
}

std::filesystem::path plot_script() {
  std::vector<std::filesystem::path> places;
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    places.push_back(exe.parent_path() / "tsg_plot.py");
    places.push_back(exe.parent_path().parent_path() / "share" / "tensegrity" / "tsg_plot.py");
  }
  places.emplace_back(TSG_PLOT_INSTALLED);
  std::string looked;
  for (const std::filesystem::path& p : places) {
    if (std::filesystem::is_regular_file(p, error)) return p;
    looked.append(looked.empty() ? "" : ", ").append(p.string());
  }
  throw std::runtime_error("the plotting script tsg_plot.py is not installed (looked at " + looked +
                           ")");
}

void draw_plot(const std::string& kind, const nlohmann::json& doc, const std::string& figure,
               const std::string& json_file, const std::vector<std::string>& options) {
  const bool own_file = !json_file.empty() && json_file != "-";
  std::filesystem::path input = json_file;
  if (!own_file) {  // a temporary copy beside the figure
    input = std::filesystem::path(figure);
    input += ".tmp-" + std::to_string(::getpid()) + ".json";
    write_file_atomically(input.string(), doc.dump() + "\n");
  }
  // The error when the figure cannot be drawn, after keeping what was measured: the temporary
  // copy under the figure's name (the job's own --json file is there already).
  const auto failure = [&](std::string message) {
    if (!own_file) {
      const std::filesystem::path keep = std::filesystem::path(figure).replace_extension(".json");
      std::filesystem::rename(input, keep);
      message.append(" (the job's JSON is kept in ").append(keep.string()).append(")");
    }
    return std::runtime_error(message);
  };
  std::filesystem::path script;
  try {
    script = plot_script();
  } catch (const std::runtime_error& e) {
    throw failure(e.what());
  }
  std::vector<std::string> args = {python(), script.string(), kind, input.string(), figure};
  args.insert(args.end(), options.begin(), options.end());
  int error = 0;
  const int status = run_script(args, error);
  if (status == 0) {
    if (!own_file) std::filesystem::remove(input);
    return;
  }
  if (status < 0)
    throw failure(missing_matplotlib(figure)
                      .append("; cannot run ")
                      .append(args[0])
                      .append(": ")
                      .append(std::strerror(error)));
  if (status == no_matplotlib_status) throw failure(missing_matplotlib(figure));
  throw failure(std::string("cannot draw ")
                    .append(figure)
                    .append(": ")
                    .append(script.string())
                    .append(" failed with status ")
                    .append(std::to_string(status)));
}

}  // namespace tsg
