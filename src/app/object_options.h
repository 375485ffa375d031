// The command-line flags that describe one tensegrity filament, shared by the mechanics jobs.
#pragma once

#include <CLI/CLI.hpp>

#include "model/tensegrity.h"
#include "model/units.h"

namespace tsg {

inline void add_object_options(CLI::App* cmd, TensegrityParams& p) {
  cmd->add_option("--kpp", p.k_pp, "Particle-particle constant")->capture_default_str();
  cmd->add_option("--kaa", p.k_aa, "Anchor-anchor constant")->capture_default_str();
  cmd->add_option("--kap", p.k_ap, "Anchor-to-particle constant")->capture_default_str();
  cmd->add_option("--anchor-distance", p.anchor_distance, "Diameters")->capture_default_str();
  cmd->add_option("--sections", p.n_sections, "Number of sections")->capture_default_str();
  cmd->add_option("--section-length", p.section_length, "Particles per section")
      ->capture_default_str();
  cmd->add_option("--bridge", p.bridge, "Bridge connection")->capture_default_str();
  cmd->add_flag("--twist-brace", p.twist_brace, "Add X-bracing between anchor sets");
  cmd->add_flag("--bridge-all-corners", p.bridge_all_corners,
                "Bridge each anchor to all four anchors of the bridged set");
}

inline void add_units_option(CLI::App* cmd, std::string& units) {
  cmd->add_option("--units", units, "microtubule or simulation")
      ->check(CLI::IsMember({"microtubule", "simulation"}))
      ->capture_default_str();
}

inline Units units_named(const std::string& name) {
  return name == "microtubule" ? microtubule_units() : Units{};
}

}  // namespace tsg
