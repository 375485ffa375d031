#include "io/xyz_trajectory.h"

#include <cstdio>

namespace tsg {

void XyzTrajectory::frame(const System& system, const NodeState& state, std::uint64_t cycle,
                          double time_s) {
  const Nodes& n = system.nodes;
  std::string text = std::to_string(n.size()) + "\n";
  char line[160];
  std::snprintf(line, sizeof line,
                "Properties=species:S:1:pos:R:3:radius:R:1:object:I:1 cycle=%llu time_s=%.9g "
                "length_unit=diameter diameter_m=%.9g\n",
                (unsigned long long)cycle, time_s, diameter_m_);
  text += line;
  text.reserve(text.size() + n.size() * 48);
  for (std::size_t i = 0; i < n.size(); ++i) {
    const Vec3d x = state.position[i];
    const int len = std::snprintf(line, sizeof line, "%c %.6f %.6f %.6f %.4g %u\n",
                                  n.kind[i] == NodeKind::particle ? 'P' : 'A', x.x, x.y, x.z,
                                  n.radius[i], n.object[i]);
    text.append(line, std::size_t(len));
  }
  out_.write(text);
  ++frames_;
}

}  // namespace tsg
