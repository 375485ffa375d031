#include "io/checkpoint.h"

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "io/atomic_file.h"

namespace tsg {
namespace {

// The first line; then one line of JSON (the header); then the nodes' positions and velocities
// as doubles in the machine's byte order (x y z of each position, then of each velocity).
constexpr const char* magic = "tsg restart 1\n";

void append(std::string& out, const std::vector<Vec3d>& v) {
  static_assert(sizeof(Vec3d) == 3 * sizeof(double));
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(Vec3d));
}

}  // namespace

void write_checkpoint(const std::string& path, const Checkpoint& c) {
  nlohmann::json outputs = nlohmann::json::array();
  for (const CheckpointOutput& o : c.outputs)
    outputs.push_back({{"file", o.file}, {"bytes", o.bytes}, {"frames", o.frames}});
  const nlohmann::json header = {{"scene", c.scene},
                                 {"cycle", c.cycle},
                                 {"nodes", c.state.position.size()},
                                 {"springs", c.springs},
                                 {"outputs", outputs}};
  std::string text = magic + header.dump() + "\n";
  append(text, c.state.position);
  append(text, c.state.velocity);
  write_file_atomically(path, text);
}

Checkpoint read_checkpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParameterError(path + ": cannot read the restart file (does it exist?)");
  std::string first, line;
  std::getline(in, first);
  if (first + "\n" != magic)
    throw ParameterError(path + ": not a restart file of this version (it starts with '" +
                         first.substr(0, 40) + "', not 'tsg restart 1')");
  std::getline(in, line);
  Checkpoint c;
  std::uint64_t nodes = 0;
  try {
    const nlohmann::json h = nlohmann::json::parse(line);
    c.scene = h.at("scene").get<std::string>();
    c.cycle = h.at("cycle").get<std::uint64_t>();
    nodes = h.at("nodes").get<std::uint64_t>();
    c.springs = h.at("springs").get<std::uint64_t>();
    for (const nlohmann::json& o : h.at("outputs"))
      c.outputs.push_back({o.at("file").get<std::string>(), o.at("bytes").get<std::uint64_t>(),
                           o.at("frames").get<std::uint64_t>()});
  } catch (const nlohmann::json::exception& e) {
    throw ParameterError(path + ":2: the restart file's header is damaged: " + e.what());
  }
  std::stringstream rest;
  rest << in.rdbuf();
  const std::string data = rest.str();
  if (data.size() != 2 * nodes * sizeof(Vec3d))
    throw ParameterError(path + ": cut short or damaged: " + std::to_string(data.size()) +
                         " bytes of state for " + std::to_string(nodes) + " nodes (" +
                         std::to_string(2 * nodes * sizeof(Vec3d)) + " expected)");
  c.state.position.resize(nodes);
  c.state.velocity.resize(nodes);
  std::memcpy(c.state.position.data(), data.data(), nodes * sizeof(Vec3d));
  std::memcpy(c.state.velocity.data(), data.data() + nodes * sizeof(Vec3d), nodes * sizeof(Vec3d));
  for (std::size_t i = 0; i < nodes; ++i)
    if (!is_finite(c.state.position[i]) || !is_finite(c.state.velocity[i]))
      throw ParameterError(path + ": node " + std::to_string(i) + "'s state is not finite");
  return c;
}

}  // namespace tsg
