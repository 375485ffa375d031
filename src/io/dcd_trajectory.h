// CHARMM DCD (io/trajectory.h): the binary trajectory VMD, MDAnalysis and MDTraj read; float32
// coordinates in Angstrom, one frame every `every` cycles from `first_cycle`, the time step in
// the header (AKMA units, as CHARMM and NAMD write it), the box as a unit cell in every frame.
// The header's frame count is brought up to date whenever the file is published or committed.
#pragma once

#include "io/atomic_file.h"
#include "io/trajectory.h"

namespace tsg {

class DcdTrajectory : public Trajectory {
 public:
  DcdTrajectory(const std::string& path, const Topology& topology, std::uint64_t every,
                std::uint64_t first_cycle, const KeptFrames* kept = nullptr);
  bool takes(std::uint64_t cycle) const override {
    return cycle >= first_ && (cycle - first_) % every_ == 0;
  }
  void frame(const System& system, const NodeState& state, std::uint64_t cycle) override;
  void commit() override;
  void close() override;
  void publish() override;
  std::uint64_t size() const override { return out_.size(); }
  const std::string& path() const override { return out_.path(); }

 private:
  void count_frames();  // the header's frame count and last step
  AtomicOutput out_;
  std::size_t nodes_;
  double angstrom_per_unit_;
  Vec3d box_;
  std::uint64_t every_, first_;
  bool closed_ = false;
};

}  // namespace tsg
