// tsg pdb info FILE, tsg pdb coarse-grain FILE -k 6: what a PDB / mmCIF file holds, and its
// k-means grains with their mean B-factors (docs/molecules.md).
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/jobs.h"
#include "app/object_options.h"
#include "app/output.h"
#include "io/atomic_file.h"
#include "io/parameter_json.h"
#include "molecule/molecule_model.h"

namespace tsg {

void add_pdb_command(CLI::App& app) {
  struct Options {
    std::string file, json, out;
    ReadOptions read;
    MoleculeModelParams coarse;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* pdb = app.add_subcommand("pdb", "Molecules from PDB / mmCIF files");
  pdb->require_subcommand(1);
  auto common = [&](CLI::App* cmd) {
    cmd->add_option("file", opt->file, "PDB or mmCIF file, plain or gzipped")->required();
    cmd->add_flag("--hydrogens", opt->read.hydrogens, "Keep hydrogen atoms");
    cmd->add_flag("--waters", opt->read.waters, "Keep water molecules");
    add_json_option(cmd, opt->json, "the result");
  };
  CLI::App* info = pdb->add_subcommand("info", "Chains, residues, atoms, B range, hetero groups");
  common(info);
  info->callback([opt] {
    const Molecule m = read_molecule(opt->file, opt->read);
    const MoleculeSummary s = summarise(m);
    std::string chains, het;
    for (const std::string& c : s.chains) chains += (chains.empty() ? "" : " ") + c;
    for (const std::string& h : s.hetero_groups) het += (het.empty() ? "" : " ") + h;
    std::printf(
        "%s: %zu atoms in %zu residues, chains %s; B-factor %.2f to %.2f A^2; hetero "
        "groups: %s\n",
        opt->file.c_str(), s.atoms, s.residues, chains.c_str(), s.b_min, s.b_max,
        het.empty() ? "none" : het.c_str());
    std::printf(
        "models in file: %zu (the first is used); dropped: %zu alternative-conformation, "
        "%zu duplicate, %zu hydrogen, %zu water atoms\n",
        m.models, m.dropped_altloc, m.dropped_duplicates, m.dropped_hydrogens, m.dropped_waters);
    const nlohmann::json doc = {{"file", opt->file},
                                {"atoms", s.atoms},
                                {"residues", s.residues},
                                {"chains", s.chains},
                                {"b_min", s.b_min},
                                {"b_max", s.b_max},
                                {"hetero_groups", s.hetero_groups},
                                {"models", m.models},
                                {"dropped_altloc", m.dropped_altloc},
                                {"dropped_duplicates", m.dropped_duplicates},
                                {"dropped_hydrogens", m.dropped_hydrogens},
                                {"dropped_waters", m.dropped_waters},
                                {"length_unit", "angstrom"}};
    write_json(opt->json, doc);
  });
  CLI::App* cg = pdb->add_subcommand("coarse-grain", "k-means grains over (x, y, z, B)");
  common(cg);
  add_parameter_options(cg, opt->coarse);
  add_out_option(cg, opt->out, "a scene of this coarse-grained molecule, NAME_coarse.toml");
  cg->callback([opt] {
    const Molecule m = read_molecule(opt->file, opt->read);
    const CoarseModel cm = coarse_grain(m, opt->coarse);
    nlohmann::json grains = nlohmann::json::array();
    std::printf("%zu atoms into %u grains (seed %llu, B weight %g):\n", m.atoms.size(),
                opt->coarse.grains, (unsigned long long)opt->coarse.kmeans_seed,
                opt->coarse.b_weight);
    for (std::size_t g = 0; g < cm.grains.size(); ++g) {
      const Grain& gr = cm.grains[g];
      std::printf(
          "  grain %zu: %zu atoms, centre (%.1f, %.1f, %.1f) A, radius %.1f A, mean B "
          "%.2f A^2\n",
          g, gr.atoms, gr.centre.x, gr.centre.y, gr.centre.z, gr.radius, gr.mean_b);
      grains.push_back({{"atoms", gr.atoms},
                        {"centre", {gr.centre.x, gr.centre.y, gr.centre.z}},
                        {"radius", gr.radius},
                        {"mean_b", gr.mean_b}});
    }
    std::printf("  %zu pairs of touching grains (atoms within %.1f A) joined by springs\n",
                cm.contacts.size(), opt->coarse.contact_angstrom);
    if (!opt->out.empty()) {
      char text[1024];
      std::snprintf(text, sizeof text,
                    "# Coarse-grained %s: %u grains (tsg pdb coarse-grain)\n[units]\n"
                    "preset = \"molecule\"\n\n[run]\ncycles = 2000\n\n"
                    "[[object]]\nname = \"molecule\"\ntype = \"molecule\"\nfile = \"%s\"\n"
                    "model = \"coarse\"\ngrains = %u\nkmeans_seed = %llu\nb_weight = %g\n",
                    opt->file.c_str(), opt->coarse.grains,
                    std::filesystem::absolute(opt->file).c_str(), opt->coarse.grains,
                    (unsigned long long)opt->coarse.kmeans_seed, opt->coarse.b_weight);
      std::filesystem::path name = std::filesystem::path(opt->file).filename();
      if (name.extension() == ".gz") name = name.stem();
      const std::string scene =
          output_file(opt->out, name.stem().string() + "_coarse.toml").string();
      write_file_atomically(scene, text);
      std::printf("wrote %s\n", scene.c_str());
    }
    const nlohmann::json doc = {
        {"file", opt->file},         {"params", parameters_json(opt->coarse)},
        {"grains", grains},          {"contacts", cm.contacts.size()},
        {"length_unit", "angstrom"}, {"b_unit", "angstrom^2"}};
    write_json(opt->json, doc);
  });
}

}  // namespace tsg
