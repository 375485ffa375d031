// Extended XYZ (io/trajectory.h): one frame per block, "N", a comment line with the frame's
// properties (Lattice, Origin, Time in ps, cycle, the species mapping), then one line per node
// "species x y z radius object", lengths in Angstrom. ASE, OVITO and VMD read it as it is.
#pragma once

#include "io/atomic_file.h"
#include "io/trajectory.h"

namespace tsg {

class XyzTrajectory : public Trajectory {
 public:
  XyzTrajectory(const std::string& path, const Topology& topology,
                const KeptFrames* kept = nullptr);
  bool takes(std::uint64_t) const override { return true; }
  void frame(const System& system, const NodeState& state, std::uint64_t cycle) override;
  void commit() override { out_.commit(); }
  void close() override { out_.close(); }
  void publish() override { out_.publish(); }
  std::uint64_t size() const override { return out_.size(); }
  const std::string& path() const override { return out_.path(); }

 private:
  AtomicOutput out_;
  Topology topology_;
  std::string header_;  // the comment line's constant part
};

}  // namespace tsg
