#include "view/video.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

extern char** environ;

namespace tsg {
namespace {

// Runs `args` (args[0] a path) with stdout and stderr into `log`; its exit status, or -1 when
// it could not start.
int run_program(const std::vector<std::string>& args, const std::string& log) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = 0;
  const int started = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (started != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The last non-empty line of ffmpeg's output: its error.
std::string last_line(const std::string& text) {
  std::string line, last;
  std::istringstream in(text);
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

}  // namespace

std::string find_program(const std::string& program) {
  auto executable = [](const std::filesystem::path& p) {
    return std::filesystem::is_regular_file(p) && ::access(p.c_str(), X_OK) == 0;
  };
  if (program.find('/') != std::string::npos) return executable(program) ? program : "";
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':'))
    if (!dir.empty() && executable(std::filesystem::path(dir) / program))
      return (std::filesystem::path(dir) / program).string();
  const std::filesystem::path debian = std::filesystem::path("/usr/bin") / program;
  return executable(debian) ? debian.string() : "";
}

VideoResult make_video(const std::string& pattern, std::uint64_t count, const std::string& video,
                       double fps, const std::string& ffmpeg) {
  const std::string name = ffmpeg.empty() ? "ffmpeg" : ffmpeg;
  const std::string program = find_program(name);
  if (program.empty())
    return {"", std::string("no video: ")
                    .append(name)
                    .append(" was not found (on Debian: sudo apt install ffmpeg); the pictures "
                            "are kept")};
  const std::filesystem::path target(video);
  const std::string tmp = (target.parent_path() / std::string(".")
                                                      .append(target.stem().string())
                                                      .append(".tmp")
                                                      .append(std::to_string(::getpid()))
                                                      .append(".mp4"))
                              .string();
  const std::string log = tmp + ".log";
  run_program({program, "-hide_banner", "-encoders"}, log);
  const bool x264 = read_text(log).find("libx264") != std::string::npos;
  char rate[32];
  std::snprintf(rate, sizeof rate, "%g", fps);
  std::vector<std::string> args = {program, "-y", "-nostdin", "-loglevel", "error", "-framerate",
                                   rate, "-start_number", "1", "-i", pattern, "-frames:v",
                                   std::to_string(count),
                                   // yuv420p, which players expect, needs even dimensions
                                   "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p"};
  if (x264)
    args.insert(args.end(), {"-c:v", "libx264", "-crf", "18"});
  else
    args.insert(args.end(), {"-c:v", "mpeg4", "-q:v", "3"});
  args.insert(args.end(), {"-movflags", "+faststart", tmp});
  const int status = run_program(args, log);
  std::error_code ignored;
  if (status != 0) {
    const std::string why = last_line(read_text(log));
    std::filesystem::remove(tmp, ignored);
    std::filesystem::remove(log, ignored);
    return {"", std::string("no video: ")
                    .append(program)
                    .append(status < 0 ? " could not be started" : " failed")
                    .append(why.empty() ? "" : ": ")
                    .append(why)
                    .append("; the pictures are kept")};
  }
  std::filesystem::remove(log, ignored);
  std::filesystem::rename(tmp, video);
  return {video, ""};
}

}  // namespace tsg
