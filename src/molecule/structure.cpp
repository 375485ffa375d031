#include "molecule/structure.h"

#include <gemmi/gz.hpp>
#include <gemmi/mmread.hpp>
#include <gemmi/modify.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>

#include "core/error.h"

namespace tsg {

template <>
const ParameterTable<ReadOptions>& parameters<ReadOptions>() {
  static const ParameterTable<ReadOptions> table{
      "object: molecule",
      {{"hydrogens", &ReadOptions::hydrogens, "", any_finite,
        "keep hydrogen (and deuterium) atoms"},
       {"waters", &ReadOptions::waters, "", any_finite, "keep water molecules"}}};
  return table;
}

namespace {

// gemmi reads PDB columns leniently ("1x.000" becomes 1); the coordinate and occupancy columns
// of every ATOM / HETATM record are checked here first, so a damaged file is refused with its
// line. (The B-factor is read as a field: 1JFF has 90 records where B = 100.00 starts a column
// late.)
void check_pdb_records(const char* data, std::size_t size, const std::string& file) {
  std::size_t line = 0, begin = 0;
  while (begin < size) {
    std::size_t end = begin;
    while (end < size && data[end] != '\n') ++end;
    ++line;
    const std::string rec(data + begin, end - begin);
    begin = end + 1;
    if (rec.rfind("ATOM  ", 0) != 0 && rec.rfind("HETATM", 0) != 0) continue;
    if (rec.size() < 54)
      throw ParameterError(file + ":" + std::to_string(line) + ": truncated ATOM/HETATM record (" +
                           std::to_string(rec.size()) + " characters, coordinates need 54)");
    auto number = [&](std::size_t from, std::size_t to, const char* what) {
      const std::string field = rec.substr(from, std::min(to, rec.size()) - from);
      char* stop = nullptr;
      std::strtod(field.c_str(), &stop);
      const bool blank_rest = std::all_of(static_cast<const char*>(stop),
                                          field.c_str() + field.size(),
                                          [](char c) { return c == ' ' || c == '\r'; });
      if (stop == field.c_str() || !blank_rest)
        throw ParameterError(file + ":" + std::to_string(line) + ": " + what +
                             " is not a number: '" + field + "'");
    };
    number(30, 38, "x (columns 31-38)");
    number(38, 46, "y (columns 39-46)");
    number(46, 54, "z (columns 47-54)");
    if (rec.size() >= 60) number(54, 60, "occupancy (columns 55-60)");
  }
}

}  // namespace

Molecule read_molecule(const std::string& file, const ReadOptions& options) {
  if (!std::filesystem::exists(file)) throw ParameterError(file + ": no such file");
  if (std::filesystem::file_size(file) == 0) throw ParameterError(file + ": the file is empty");
  gemmi::Structure st;
  try {
    gemmi::MaybeGzipped input(file);
    gemmi::CharArray text = gemmi::read_into_buffer(input);
    if (text.size() == 0) throw ParameterError(file + ": the file is empty");
    if (gemmi::coor_format_from_content(text.data(), text.data() + text.size()) ==
        gemmi::CoorFormat::Pdb)
      check_pdb_records(text.data(), text.size(), file);
    st = gemmi::read_structure_from_char_array(text.data(), text.size(), file);
  } catch (const ParameterError&) {
    throw;
  } catch (const std::exception& e) {
    std::string reason = e.what();
    std::replace(reason.begin(), reason.end(), '\n', ' ');
    throw ParameterError(file + ": not a readable PDB or mmCIF file: " + reason);
  }
  Molecule m;
  m.file = file;
  m.models = st.models.size();
  if (st.models.empty() || st.models[0].chains.empty())
    throw ParameterError(file + ": no atoms found (is it a PDB or mmCIF coordinate file?)");
  // gemmi's removal of alternative conformations also removes exact duplicates (an atom of the
  // same name in the same residue, without an altloc): the two are counted apart.
  const auto count = [&](bool with_altloc) {
    std::size_t n = 0;
    for (const gemmi::Chain& c : st.models[0].chains)
      for (const gemmi::Residue& r : c.residues)
        for (const gemmi::Atom& a : r.atoms) n += !with_altloc || a.altloc != '\0';
    return n;
  };
  const std::size_t before = count(false), altloc_before = count(true);
  gemmi::remove_alternative_conformations(st.models[0]);  // keeps the first conformer
  const std::size_t altloc_after = count(true);
  for (const gemmi::Chain& c : st.models[0].chains)
    for (const gemmi::Residue& r : c.residues) {
      const bool water = r.is_water();
      for (const gemmi::Atom& a : r.atoms) {
        if (water && !options.waters) {
          ++m.dropped_waters;
          continue;
        }
        if (a.element.is_hydrogen() && !options.hydrogens) {
          ++m.dropped_hydrogens;
          continue;
        }
        // gemmi reads "nan", "inf" and 1e308 as numbers: such an atom is refused here, by name.
        const bool placed = std::isfinite(a.pos.x) && std::isfinite(a.pos.y) &&
                            std::isfinite(a.pos.z) &&
                            std::abs(a.pos.x) <= max_coordinate_angstrom &&
                            std::abs(a.pos.y) <= max_coordinate_angstrom &&
                            std::abs(a.pos.z) <= max_coordinate_angstrom;
        if (!placed || !std::isfinite(a.b_iso) || !std::isfinite(a.occ))
          throw ParameterError(file + ": atom " + std::to_string(a.serial) + " (" + a.name + " " +
                               r.name + " " + c.name + std::to_string(r.seqid.num.value) + "): " +
                               (placed ? "B-factor and occupancy must be finite"
                                       : "coordinates must be finite and within " +
                                             number(max_coordinate_angstrom) + " A") +
                               ", got (" + number(a.pos.x) + ", " + number(a.pos.y) + ", " +
                               number(a.pos.z) + "), B " + number(a.b_iso) + ", occupancy " +
                               number(a.occ));
        Atom atom;
        atom.chain = c.name;
        atom.residue = r.name;
        atom.name = a.name;
        atom.element = a.element.name();
        atom.sequence = r.seqid.num.value;
        atom.hetero = r.het_flag == 'H';
        atom.position = {a.pos.x, a.pos.y, a.pos.z};
        atom.b_factor = a.b_iso;
        atom.occupancy = a.occ;
        m.atoms.push_back(atom);
      }
    }
  const std::size_t dropped = before - count(false);
  m.dropped_altloc = std::min(dropped, altloc_before - altloc_after);
  m.dropped_duplicates = dropped - m.dropped_altloc;
  if (m.atoms.empty()) throw ParameterError(file + ": no atoms left after the filters");
  return m;
}

MoleculeSummary summarise(const Molecule& m) {
  MoleculeSummary s;
  s.atoms = m.atoms.size();
  s.b_min = HUGE_VAL, s.b_max = -HUGE_VAL;
  std::set<std::tuple<std::string, int, std::string>> residues;
  std::set<std::string> het;
  for (const Atom& a : m.atoms) {
    if (std::find(s.chains.begin(), s.chains.end(), a.chain) == s.chains.end())
      s.chains.push_back(a.chain);
    residues.insert({a.chain, a.sequence, a.residue});
    if (a.hetero && a.residue != "HOH") het.insert(a.residue);
    s.b_min = std::min(s.b_min, a.b_factor);
    s.b_max = std::max(s.b_max, a.b_factor);
  }
  s.residues = residues.size();
  s.hetero_groups.assign(het.begin(), het.end());
  return s;
}

double van_der_waals_radius(const std::string& element) {
  static const std::map<std::string, double> bondi = {
      {"H", 1.20}, {"C", 1.70},  {"N", 1.55},  {"O", 1.52},  {"F", 1.47},
      {"P", 1.80}, {"S", 1.80},  {"Cl", 1.75}, {"Mg", 1.73}, {"Na", 2.27},
      {"K", 2.75}, {"Zn", 1.39}, {"Se", 1.90}, {"Br", 1.85}, {"I", 1.98}};
  const auto it = bondi.find(element);
  return it == bondi.end() ? 1.8 : it->second;
}

}  // namespace tsg
