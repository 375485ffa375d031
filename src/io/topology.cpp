#include "io/topology.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "io/atomic_file.h"

namespace tsg {
namespace {

std::string format(const char* f, auto... values) {
  char line[256];
  const int n = std::snprintf(line, sizeof line, f, values...);
  return std::string(line, std::size_t(std::clamp(n, 0, int(sizeof line) - 1)));
}

// Each spring once, as a pair of nodes.
std::vector<std::pair<std::uint32_t, std::uint32_t>> bonds(const System& system) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> b;
  b.reserve(system.springs.size());
  for (const Spring& s : system.springs)
    if (s.a != s.b) b.emplace_back(std::min(s.a, s.b), std::max(s.a, s.b));
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end()), b.end());
  return b;
}

// PDB's atom name field: a name of one-letter element starts in its second column.
std::string pdb_atom_name(const AtomName& n) {
  std::string name = n.name.substr(0, 4);
  if (name.size() < 4 && n.element.size() < 2) name = " " + name;
  name.resize(4, ' ');
  return name;
}

}  // namespace

void write_psf(const std::string& path, const System& system, const Topology& topology) {
  const std::size_t n = topology.size();
  std::string text = "PSF EXT NAMD\n\n       2 !NTITLE\n";
  text.append(" REMARKS tensegrity topology: one atom per node, one bond per spring\n");
  text.append(
      format(" REMARKS element C = particle, X = anchor (molecules: their atoms); "
             "1 length unit = %.9g A\n\n",
             topology.angstrom_per_unit));
  text.append(format("%10zu !NATOM\n", n));
  for (std::size_t i = 0; i < n; ++i) {
    const AtomName& a = topology.name(i);
    text.append(format("%10zu O%-7u %-8d %-8s %-8s %-6s %14.6f %14.6f %11d\n", i + 1,
                       unsigned(system.nodes.object[i]), topology.residue_number[i],
                       a.residue.c_str(), a.name.c_str(), a.element.c_str(), 0.0, topology.mass_amu,
                       0));
  }
  const auto b = bonds(system);
  text.append(format("\n%10zu !NBOND: bonds\n", b.size()));
  for (std::size_t i = 0; i < b.size(); ++i)
    text.append(format("%10u%10u%s", b[i].first + 1, b[i].second + 1,
                       i % 4 == 3 || i + 1 == b.size() ? "\n" : ""));
  for (const char* section : {"NTHETA: angles", "NPHI: dihedrals", "NIMPHI: impropers",
                              "NDON: donors", "NACC: acceptors"})
    text.append(format("\n%10d !%s\n", 0, section));
  write_file_atomically(path, text);
}

bool write_pdb(const std::string& path, const System& system, const Topology& topology,
               const std::vector<Vec3d>& positions) {
  const std::size_t n = topology.size();
  const double a = topology.angstrom_per_unit;
  if (n > 99999) return false;
  for (std::size_t i = 0; i < n; ++i)
    for (double c : {positions[i].x, positions[i].y, positions[i].z})
      if (!(c * a > -999.9995 && c * a < 9999.9995)) return false;
  std::string text = format(
      "REMARK   1 TENSEGRITY: ONE ATOM PER NODE (C PARTICLE, X ANCHOR), ONE CONECT PER "
      "SPRING\n");
  const Vec3d box = topology.box_size;
  text.append(format("CRYST1%9.3f%9.3f%9.3f%7.2f%7.2f%7.2f P 1           1\n", box.x, box.y, box.z,
                     90.0, 90.0, 90.0));
  for (std::size_t i = 0; i < n; ++i) {
    const AtomName& m = topology.name(i);
    const std::string chain = m.chain.empty() ? " " : m.chain.substr(0, 1);
    std::string element = m.element.substr(0, 2);  // upper case, as PDB writes it
    for (char& c : element) c = char(std::toupper(static_cast<unsigned char>(c)));
    text.append(format("ATOM  %5zu %s %-3.3s %s%4d    %8.3f%8.3f%8.3f%6.2f%6.2f          %2.2s\n",
                       i + 1, pdb_atom_name(m).c_str(), m.residue.c_str(), chain.c_str(),
                       topology.residue_number[i] % 10000, positions[i].x * a, positions[i].y * a,
                       positions[i].z * a, 1.0, 0.0, element.c_str()));
  }
  std::vector<std::vector<std::uint32_t>> bonded(n);
  for (const auto& [p, q] : bonds(system)) {
    bonded[p].push_back(q);
    bonded[q].push_back(p);
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < bonded[i].size(); j += 4) {
      text.append(format("CONECT%5zu", i + 1));
      for (std::size_t k = j; k < std::min(j + 4, bonded[i].size()); ++k)
        text.append(format("%5u", bonded[i][k] + 1));
      text.append("\n");
    }
  text.append("END\n");
  write_file_atomically(path, text);
  return true;
}

void write_lammps_data(const std::string& path, const System& system, const Topology& topology,
                       const std::vector<Vec3d>& positions) {
  const std::size_t n = topology.size();
  const double a = topology.angstrom_per_unit;
  // An atom type per element, in order of first appearance (particles 1, anchors 2 in a
  // tensegrity scene).
  std::vector<std::string> elements;
  std::vector<std::uint32_t> type_of_name(topology.names.size());
  for (std::size_t k = 0; k < topology.names.size(); ++k) {
    const std::string& e = topology.names[k].element;
    const auto it = std::find(elements.begin(), elements.end(), e);
    type_of_name[k] = std::uint32_t(it - elements.begin()) + 1;
    if (it == elements.end()) elements.push_back(e);
  }
  const auto b = bonds(system);
  const Vec3d lo = topology.box_origin, hi = topology.box_origin + topology.box_size;
  std::string text =
      "LAMMPS data file: tensegrity topology, units real (Angstrom), atom_style "
      "full, a bond per spring (docs/outputs.md)\n\n";
  text.append(format("%zu atoms\n%zu bonds\n%zu atom types\n1 bond types\n\n", n, b.size(),
                     elements.size()));
  text.append(format("%.6f %.6f xlo xhi\n%.6f %.6f ylo yhi\n%.6f %.6f zlo zhi\n\nMasses\n\n", lo.x,
                     hi.x, lo.y, hi.y, lo.z, hi.z));
  for (std::size_t t = 0; t < elements.size(); ++t)
    text.append(format("%zu %.9g # %s\n", t + 1, topology.mass_amu, elements[t].c_str()));
  text.append("\nAtoms # full\n\n");
  for (std::size_t i = 0; i < n; ++i)
    text.append(format("%zu %u %u 0 %.6f %.6f %.6f\n", i + 1, system.nodes.object[i] + 1,
                       type_of_name[topology.name_of[i]], positions[i].x * a, positions[i].y * a,
                       positions[i].z * a));
  text.append("\nBonds\n\n");
  for (std::size_t k = 0; k < b.size(); ++k)
    text.append(format("%zu 1 %u %u\n", k + 1, b[k].first + 1, b[k].second + 1));
  write_file_atomically(path, text);
}

}  // namespace tsg
