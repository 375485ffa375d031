// Trajectories the field's tools read (docs/outputs.md), chosen by the file's suffix: extended
// XYZ (.xyz: text, every frame with its own time; ASE, OVITO, VMD) or CHARMM DCD (.dcd:
// binary float32, evenly spaced frames; VMD, MDAnalysis, MDTraj), both in Angstrom and ps, with
// the scene's topology (io/topology.h) written beside them as a PSF and a PDB.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "core/system.h"
#include "io/topology.h"

namespace tsg {

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  // Whether a frame at `cycle` belongs in the file (a DCD takes only its evenly spaced ones).
  virtual bool takes(std::uint64_t cycle) const = 0;
  // The first topology.size() nodes of `state`; radii and objects from `system`.
  virtual void frame(const System& system, const NodeState& state, std::uint64_t cycle) = 0;
  virtual void commit() = 0;   // AtomicOutput::commit
  virtual void close() = 0;    // AtomicOutput::close
  virtual void publish() = 0;  // AtomicOutput::publish: the frames so far under the name
  virtual std::uint64_t size() const = 0;  // bytes written
  std::uint64_t frames() const { return frames_; }
  virtual const std::string& path() const = 0;

 protected:
  std::uint64_t frames_ = 0;
};

// A trajectory whose frames come every `every` cycles from `first_cycle` on (a DCD's header
// says so; an XYZ frame carries its own cycle and time). `kept`: going on with the committed
// file's first `kept.bytes` bytes holding `kept.frames` frames (a resumed run). Throws
// ParameterError for a suffix other than .xyz and .dcd.
struct KeptFrames {
  std::uint64_t bytes = 0, frames = 0;
};
std::unique_ptr<Trajectory> open_trajectory(const std::string& path, const Topology& topology,
                                            std::uint64_t every, std::uint64_t first_cycle,
                                            const KeptFrames* kept = nullptr);

// "extended XYZ" or "CHARMM DCD" for a trajectory's path, "" for another suffix.
std::string trajectory_format(const std::string& path);

// The topology files beside a trajectory PATH.xyz / PATH.dcd: PATH.psf, PATH.data (LAMMPS data
// of the first frame) and PATH.pdb (the first frame with CONECT) when the scene fits a PDB's
// columns. Returns the files written.
std::vector<std::string> write_topology_files(const std::string& trajectory_path,
                                              const System& system, const Topology& topology);

}  // namespace tsg
