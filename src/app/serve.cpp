// tsg serve: a scene shared by several users over NanoVer's protocol (docs/network.md).
#include <atomic>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "app/jobs.h"
#include "app/output.h"
#include "io/atomic_file.h"
#include "net/server.h"

namespace tsg {
namespace {

std::atomic<bool> stop_serving{false};
void stop_on_signal(int) { stop_serving = true; }

// 128 random bits as hex, for a server reachable from other machines.
std::string random_token() {
  std::ifstream in("/dev/urandom", std::ios::binary);
  unsigned char bytes[16] = {};
  if (!in.read(reinterpret_cast<char*>(bytes), sizeof bytes))
    throw std::runtime_error("cannot read /dev/urandom for a token; give --token-file");
  std::string out;
  for (unsigned char b : bytes) {
    const char* hex = "0123456789abcdef";
    out += hex[b >> 4];
    out += hex[b & 15];
  }
  return out;
}

std::string read_token(const std::string& file) {
  std::ifstream in(file);
  std::string token;
  if (!in || !std::getline(in, token))
    throw std::runtime_error(file + ": cannot read a token from its first line");
  while (!token.empty() && (token.back() == '\r' || token.back() == ' ')) token.pop_back();
  if (token.size() < 16)
    throw std::runtime_error(file + ":1: a token of at least 16 characters is needed");
  return token;
}

}  // namespace

void add_serve_command(CLI::App& app) {
  struct Opts {
    std::string scene, json, token_file, port_file;
    ServeOptions serve;
  };
  auto o = std::make_shared<Opts>();
  o->serve.web_dir = TSG_WEB_DIR;
  CLI::App* cmd = app.add_subcommand(
      "serve", "Share a scene with several users over NanoVer's protocol (docs/network.md)");
  cmd->add_option("scene", o->scene, "Scene file (TOML, see docs/scenes.md)")->required();
  cmd->add_option("--port", o->serve.port, "TCP port (0: any free one)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--bind", o->serve.bind, "Address to listen on; any but loopback needs a token")
      ->capture_default_str();
  cmd->add_option("--token-file", o->token_file,
                  "A file whose first line is the token clients must give (?token=...)");
  cmd->add_option("--rate", o->serve.rate_hz, "Frames published per second")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 1000.0));
  cmd->add_option("--backend", o->serve.backend, "Backend instead of the scene's");
  cmd->add_option("--cycles-per-frame", o->serve.cycles_per_frame,
                  "Cycles per hands frame (default: the scene's [hands] pace)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--hands", o->serve.hands,
                  "Users whose avatar hands become particle hands, parked below the scene until "
                  "a user's avatar takes a pair (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0, 64));
  cmd->add_flag("--paused", o->serve.paused, "Start paused (playback/play starts it)");
  cmd->add_option("--web", o->serve.web_dir, "Folder of the browser client to serve")
      ->capture_default_str();
  cmd->add_option("--port-file", o->port_file, "Write the port listened on to this file");
  cmd->add_option("--discovery-port", o->serve.discovery_port,
                  "UDP port of NanoVer's discovery, where the server is announced twice a second "
                  "(0: not announced)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--name", o->serve.name,
                  "Name announced to NanoVer's clients (default: tsg: SCENE)");
  add_json_option(cmd, o->json, "a summary when the server stops");
  cmd->callback([o] {
    if (!o->token_file.empty()) o->serve.token = read_token(o->token_file);
    if (!is_loopback(o->serve.bind) && o->serve.token.empty()) {
      o->serve.token = random_token();
      std::fprintf(stderr, "tsg serve: clients must give this token (shown once): %s\n",
                   o->serve.token.c_str());
    }
    const Scene scene = load_scene(o->scene, terminal_progress());
    stop_serving = false;
    auto* previous_int = std::signal(SIGINT, stop_on_signal);
    auto* previous_term = std::signal(SIGTERM, stop_on_signal);
    const ServeReport r = serve(
        scene, o->serve,
        [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); }, stop_serving,
        [&](int port) {
          std::fprintf(stderr,
                       "tsg serve: %s on ws://%s:%d/ (NanoVer clients), http://%s:%d/ (the "
                       "browser client); Ctrl-C stops\n",
                       o->scene.c_str(), o->serve.bind.c_str(), port, o->serve.bind.c_str(), port);
          if (!o->port_file.empty())
            write_file_atomically(o->port_file, std::to_string(port) + "\n");
        });
    std::signal(SIGINT, previous_int);
    std::signal(SIGTERM, previous_term);
    std::fprintf(
        stderr,
        "tsg serve: stopped after %.1f s: %llu clients, %llu refused, %llu frames, %llu cycles\n",
        r.seconds, (unsigned long long)r.clients, (unsigned long long)r.refused,
        (unsigned long long)r.frames_published, (unsigned long long)r.cycles);
    write_json(o->json, {{"port", r.port},
                         {"clients", r.clients},
                         {"refused", r.refused},
                         {"frames_published", r.frames_published},
                         {"cycles", r.cycles},
                         {"seconds", r.seconds}});
  });
}

}  // namespace tsg
