#include "io/trajectory.h"

#include <filesystem>

#include "core/error.h"
#include "io/dcd_trajectory.h"
#include "io/xyz_trajectory.h"

namespace tsg {

std::string trajectory_format(const std::string& path) {
  const std::string suffix = std::filesystem::path(path).extension().string();
  return suffix == ".xyz" ? "extended XYZ" : suffix == ".dcd" ? "CHARMM DCD" : "";
}

std::unique_ptr<Trajectory> open_trajectory(const std::string& path, const Topology& topology,
                                            std::uint64_t every, std::uint64_t first_cycle,
                                            const KeptFrames* kept) {
  const std::string format = trajectory_format(path);
  if (format == "extended XYZ") return std::make_unique<XyzTrajectory>(path, topology, kept);
  if (format == "CHARMM DCD")
    return std::make_unique<DcdTrajectory>(path, topology, every, first_cycle, kept);
  throw ParameterError("trajectory '" + path +
                       "': the file's suffix says its format: .xyz (extended XYZ) or .dcd "
                       "(CHARMM DCD)");
}

std::vector<std::string> write_topology_files(const std::string& trajectory_path,
                                              const System& system, const Topology& topology) {
  std::filesystem::path p(trajectory_path);
  std::vector<std::string> written;
  const std::string psf = p.replace_extension(".psf").string();
  write_psf(psf, system, topology);
  written.push_back(psf);
  const std::string data = p.replace_extension(".data").string();
  write_lammps_data(data, system, topology, system.nodes.position);
  written.push_back(data);
  const std::string pdb = p.replace_extension(".pdb").string();
  if (write_pdb(pdb, system, topology, system.nodes.position)) written.push_back(pdb);
  return written;
}

}  // namespace tsg
