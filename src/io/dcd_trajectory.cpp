#include "io/dcd_trajectory.h"

#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace tsg {
namespace {

// One AKMA time unit (CHARMM's, in which a DCD gives its time step) in ps.
constexpr double akma_ps = 0.04888821;
// Where the header's frame count and last step are: after the record length and "CORD".
constexpr std::uint64_t frame_count_offset = 8, last_step_offset = 20;

void put(std::string& out, const auto& value) {
  char bytes[sizeof value];
  std::memcpy(bytes, &value, sizeof value);
  out.append(bytes, sizeof value);
}

// A Fortran unformatted record: its length before and after.
void record(std::string& out, const std::string& body) {
  put(out, std::int32_t(body.size()));
  out.append(body);
  put(out, std::int32_t(body.size()));
}

std::int32_t int32(std::uint64_t v, const std::string& path, const char* what) {
  if (v > std::uint64_t(std::numeric_limits<std::int32_t>::max()))
    throw std::runtime_error("cannot write '" + path + "': the " + what + " (" + std::to_string(v) +
                             ") is beyond what a DCD holds (2^31 - 1)");
  return std::int32_t(v);
}

}  // namespace

DcdTrajectory::DcdTrajectory(const std::string& path, const Topology& topology, std::uint64_t every,
                             std::uint64_t first_cycle, const KeptFrames* kept)
    : out_(kept ? AtomicOutput(path, kept->bytes) : AtomicOutput(path)),
      nodes_(topology.size()),
      angstrom_per_unit_(topology.angstrom_per_unit),
      box_(topology.box_size),
      every_(every ? every : 1),
      first_(first_cycle) {
  if (kept) {
    frames_ = kept->frames;
    return;
  }
  std::string body = "CORD";
  std::int32_t control[20] = {};
  control[1] = int32(first_cycle, path, "first cycle");
  control[2] = int32(every_, path, "cycles between frames");
  const float delta = float(topology.ps_per_cycle / akma_ps);
  std::memcpy(&control[9], &delta, sizeof delta);
  control[10] = 1;   // a unit cell in every frame
  control[19] = 24;  // CHARMM's format version 24
  for (std::int32_t c : control) put(body, c);
  std::string header;
  record(header, body);
  body.clear();
  put(body, std::int32_t(2));
  std::string title = "REMARKS tensegrity trajectory: Angstrom, one atom per node (topology: .psf)";
  title.resize(80, ' ');
  body.append(title);
  char line[96];
  std::snprintf(line, sizeof line, "REMARKS time step %.9g ps%s", topology.ps_per_cycle,
                topology.physical_time ? "" : " (no time scale: 1 ps stands for 1 cycle)");
  title = line;
  title.resize(80, ' ');
  body.append(title);
  record(header, body);
  body.clear();
  put(body, int32(nodes_, path, "node count"));
  record(header, body);
  out_.write(header);
}

void DcdTrajectory::frame(const System&, const NodeState& state, std::uint64_t) {
  std::string f;
  f.reserve(48 + 8 + 3 * (nodes_ * 4 + 8));
  std::string cell;
  for (double v : {box_.x, 90.0, box_.y, 90.0, 90.0, box_.z}) put(cell, v);
  record(f, cell);
  std::string axis(nodes_ * sizeof(float), '\0');
  for (int k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < nodes_; ++i) {
      const Vec3d& x = state.position[i];
      const float v = float((k == 0 ? x.x : k == 1 ? x.y : x.z) * angstrom_per_unit_);
      std::memcpy(axis.data() + i * sizeof v, &v, sizeof v);
    }
    record(f, axis);
  }
  out_.write(f);
  ++frames_;
}

void DcdTrajectory::count_frames() {
  std::string count, step;
  put(count, int32(frames_, out_.path(), "frame count"));
  put(step, int32(frames_ ? first_ + (frames_ - 1) * every_ : first_, out_.path(), "last cycle"));
  out_.overwrite(frame_count_offset, count);
  out_.overwrite(last_step_offset, step);
}

void DcdTrajectory::close() {
  count_frames();
  out_.close();
  closed_ = true;
}

void DcdTrajectory::commit() {
  if (!closed_) count_frames();
  out_.commit();
  closed_ = false;
}

void DcdTrajectory::publish() {
  count_frames();
  out_.publish();
}

}  // namespace tsg
