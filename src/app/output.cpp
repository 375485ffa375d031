#include "app/output.h"

#include <unistd.h>

#include <cstdio>
#include <regex>
#include <stdexcept>

#include "io/atomic_file.h"

namespace tsg {
namespace {

int json_stdout = -1;  // the real stdout while stdout points at stderr (--json -)

void divert_stdout_to_stderr() {
  if (json_stdout >= 0) return;
  std::fflush(stdout);
  json_stdout = ::dup(1);
  if (json_stdout < 0 || ::dup2(2, 1) < 0)
    throw std::runtime_error("--json -: cannot point stdout at stderr");
}

}  // namespace

void add_json_option(CLI::App* cmd, std::string& file, const std::string& what) {
  cmd->add_option("--json", file,
                  "Write " + what + " as JSON to this file ('-': stdout, the text to stderr)");
  cmd->parse_complete_callback([&file] {
    if (file == "-") divert_stdout_to_stderr();
  });
}

void write_json(const std::string& file, const nlohmann::json& doc) {
  if (file.empty()) return;
  const std::string text = doc.dump(2) + "\n";
  if (file != "-") {
    write_file_atomically(file, text);
    return;
  }
  std::fflush(stdout);
  const int fd = json_stdout >= 0 ? json_stdout : 1;
  for (std::size_t done = 0; done < text.size();) {
    const ::ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n <= 0) throw std::runtime_error("--json -: cannot write to stdout");
    done += std::size_t(n);
  }
}

CLI::Option* add_out_option(CLI::App* cmd, std::string& dir, const std::string& what) {
  // The folder is created with its parents, but never one at the root of the file system (a
  // typo such as /nonexistent/dir, run as root, would make /nonexistent).
  const CLI::Validator not_at_root(
      [](std::string& v) -> std::string {
        std::filesystem::path p = std::filesystem::absolute(v).lexically_normal();
        std::error_code error;
        while (p.has_relative_path() && !std::filesystem::exists(p, error)) {
          if (p.parent_path() == p.root_path())
            return "the folder " + p.string() +
                   " does not exist, and tsg creates no folder at the root of the file system";
          p = p.parent_path();
        }
        return "";
      },
      "", "DIR");
  return cmd->add_option("--out", dir, "Folder for " + what + " (created)")
      ->check(not_at_root)
      ->capture_default_str();
}

std::filesystem::path output_file(const std::string& dir, const std::string& name) {
  std::filesystem::create_directories(dir);
  return std::filesystem::path(dir) / name;
}

SceneProgress terminal_progress() {
  if (!isatty(STDERR_FILENO)) return {};
  return [](const std::string& step) { std::fprintf(stderr, "tsg: %s ...\n", step.c_str()); };
}

void parse_size(const std::string& text, int& width, int& height) {
  std::smatch m;
  if (!std::regex_match(text, m, std::regex(R"((\d{1,5})x(\d{1,5}))")))
    throw std::runtime_error("--size " + text + ": expected WIDTHxHEIGHT, e.g. 1280x720");
  width = std::stoi(m[1]), height = std::stoi(m[2]);
  if (width < 1 || height < 1)
    throw std::runtime_error("--size " + text + ": must be at least 1x1");
}

}  // namespace tsg
