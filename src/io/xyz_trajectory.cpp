#include "io/xyz_trajectory.h"

#include <cstdio>

namespace tsg {

XyzTrajectory::XyzTrajectory(const std::string& path, const Topology& topology,
                             const KeptFrames* kept)
    : out_(kept ? AtomicOutput(path, kept->bytes) : AtomicOutput(path)), topology_(topology) {
  if (kept) frames_ = kept->frames;
  const Vec3d o = topology.box_origin, b = topology.box_size;
  char line[400];
  std::snprintf(line, sizeof line,
                "Lattice=\"%.6f 0 0 0 %.6f 0 0 0 %.6f\" Origin=\"%.6f %.6f %.6f\" pbc=\"F F F\" "
                "Properties=species:S:1:pos:R:3:radius:R:1:object:I:1 length_unit=angstrom "
                "time_unit=%s particle=%s anchor=%s",
                b.x, b.y, b.z, o.x, o.y, o.z, topology.physical_time ? "ps" : "cycle",
                particle_element, anchor_element);
  header_ = line;
}

void XyzTrajectory::frame(const System& system, const NodeState& state, std::uint64_t cycle) {
  const Nodes& n = system.nodes;
  const std::size_t count = topology_.size();
  const double a = topology_.angstrom_per_unit;
  std::string text = std::to_string(count) + "\n" + header_;
  char line[160];
  std::snprintf(line, sizeof line, " Time=%.9g cycle=%llu\n",
                double(cycle) * topology_.ps_per_cycle, (unsigned long long)cycle);
  text.append(line);
  text.reserve(text.size() + count * 56);
  for (std::size_t i = 0; i < count; ++i) {
    const Vec3d x = state.position[i] * a;
    const int len = std::snprintf(line, sizeof line, "%s %.6f %.6f %.6f %.6g %u\n",
                                  topology_.name(i).element.c_str(), x.x, x.y, x.z, n.radius[i] * a,
                                  n.object[i]);
    text.append(line, std::size_t(len));
  }
  out_.write(text);
  ++frames_;
}

}  // namespace tsg
