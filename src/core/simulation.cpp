#include "core/simulation.h"

#include <cmath>
#include <string>

#include "core/error.h"

namespace tsg {

Simulation::Simulation(System system, std::unique_ptr<Backend> backend, Environment env)
    : Simulation(std::cref(system), std::move(backend), env) {
  owned_ = std::make_unique<System>(std::move(system));
  system_ = owned_.get();
}

Simulation::Simulation(std::reference_wrapper<const System> system,
                       std::unique_ptr<Backend> backend, Environment env)
    : system_(&system.get()), backend_(std::move(backend)), env_(env) {
  validate(*system_);
  validate(env_);
  backend_->load(*system_);
  for (std::uint32_t i = 0; i < system_->nodes.size(); ++i)
    if (system_->nodes.fixed[i]) fixed_nodes_.push_back(i);
}

System& Simulation::own_system() {
  if (!owned_) {
    owned_ = std::make_unique<System>(*system_);
    system_ = owned_.get();
  }
  return *owned_;
}

void Simulation::set_environment(const Environment& env) {
  validate(env);
  env_ = env;
}

void Simulation::check_node(std::uint32_t node) const {
  if (node >= system_->nodes.size())
    throw ParameterError("node " + std::to_string(node) + " does not exist (" +
                         std::to_string(system_->nodes.size()) + " nodes)");
}

void Simulation::set_force(std::uint32_t node, Vec3d force) {
  check_node(node);
  if (!is_finite(force))
    throw ParameterError("force on node " + std::to_string(node) + " must be finite");
  if (external_.force.empty()) external_.force.assign(system_->nodes.size(), {});
  external_.force[node] = force;
  external_dirty_ = true;
}

void Simulation::clear_forces() {
  external_.force.clear();
  external_dirty_ = true;
}

std::size_t Simulation::add_trap(std::uint32_t node, Vec3d target, double stiffness) {
  check_node(node);
  if (!is_finite(target)) throw ParameterError("trap target must be finite");
  if (!std::isfinite(stiffness) || stiffness < 0)
    throw ParameterError("trap stiffness must be finite and >= 0, got " + number(stiffness));
  external_dirty_ = true;
  // The first free slot, so that traps added and removed for ever (the network's interactions)
  // take bounded memory.
  for (std::size_t k = 0; k < traps_.size(); ++k)
    if (!traps_[k]) {
      traps_[k] = Trap{node, target, stiffness};
      return k;
    }
  traps_.push_back(Trap{node, target, stiffness});
  return traps_.size() - 1;
}

void Simulation::set_trap(std::size_t trap, Vec3d target, double stiffness) {
  if (!std::isfinite(stiffness) || stiffness < 0)
    throw ParameterError("trap stiffness must be finite and >= 0, got " + number(stiffness));
  move_trap(trap, target);
  traps_[trap]->stiffness = stiffness;
}

void Simulation::move_trap(std::size_t trap, Vec3d target) {
  if (trap >= traps_.size() || !traps_[trap])
    throw ParameterError("trap " + std::to_string(trap) + " does not exist");
  if (!is_finite(target)) throw ParameterError("trap target must be finite");
  traps_[trap]->target = target;
  external_dirty_ = true;
}

void Simulation::remove_trap(std::size_t trap) {
  if (trap >= traps_.size() || !traps_[trap])
    throw ParameterError("trap " + std::to_string(trap) + " does not exist");
  traps_[trap].reset();
  external_dirty_ = true;
}

void Simulation::set_rest_lengths(std::size_t first, const std::vector<double>& rest) {
  if (first > system_->springs.size() || rest.size() > system_->springs.size() - first)
    throw ParameterError("rest lengths for springs " + std::to_string(first) + " to " +
                         std::to_string(first + rest.size()) + ": only " +
                         std::to_string(system_->springs.size()) + " springs");
  for (std::size_t i = 0; i < rest.size(); ++i)
    if (!std::isfinite(rest[i]) || rest[i] < 0)
      throw ParameterError("rest length of spring " + std::to_string(first + i) +
                           " must be finite and >= 0, got " + number(rest[i]));
  std::vector<Spring>& springs = own_system().springs;
  for (std::size_t i = 0; i < rest.size(); ++i) springs[first + i].rest = rest[i];
  backend_->update_springs(springs);
}

std::size_t Simulation::set_spring_constants(std::uint32_t object, SpringRole role, double k) {
  return set_spring_constants(std::vector<std::uint32_t>{object}, {role}, k);
}

std::size_t Simulation::set_spring_constants(const std::vector<std::uint32_t>& objects,
                                             const std::vector<SpringRole>& roles, double k) {
  if (!std::isfinite(k) || k < 0)
    throw ParameterError(std::string("spring constant (") +
                         (roles.empty() ? "no role" : to_string(roles[0])) +
                         ") must be finite and >= 0, got " + number(k));
  std::vector<std::uint8_t> chosen_object, chosen_role(256, 0);
  for (std::uint32_t o : objects) {
    if (o >= chosen_object.size()) chosen_object.resize(std::size_t(o) + 1, 0);
    chosen_object[o] = 1;
  }
  for (SpringRole r : roles) chosen_role[std::size_t(r)] = 1;
  const std::vector<std::uint32_t>& owner = system_->nodes.object;
  const auto takes = [&](std::uint32_t node, SpringRole role) {
    return chosen_role[std::size_t(role)] && owner[node] < chosen_object.size() &&
           chosen_object[owner[node]];
  };
  std::size_t changed = 0;
  for (std::size_t i = 0; i < system_->springs.size(); ++i) {
    const Spring& s = system_->springs[i];
    const bool a = takes(s.a, s.role_a), b = takes(s.b, s.role_b);
    if (!a && !b) continue;
    Spring& changing = own_system().springs[i];
    if (a) changing.k_a = k, ++changed;
    if (b) changing.k_b = k, ++changed;
  }
  if (changed) backend_->update_springs(system_->springs);
  return changed;
}

void Simulation::move_fixed(const std::vector<KinematicMove>& moves) {
  for (const KinematicMove& m : moves) {
    check_node(m.node);
    if (!system_->nodes.fixed[m.node])
      throw ParameterError("node " + std::to_string(m.node) +
                           " is not fixed: only fixed (kinematic) nodes can be moved");
    if (!is_finite(m.position) || !is_finite(m.velocity))
      throw ParameterError("node " + std::to_string(m.node) +
                           ": kinematic position and velocity must be finite");
  }
  backend_->move_fixed(moves);
}

RunReport Simulation::run(std::uint64_t cycles) {
  if (external_dirty_) {
    external_.traps.clear();
    for (const auto& t : traps_)
      if (t) external_.traps.push_back(*t);
    backend_->set_external(external_);
    external_dirty_ = false;
  }
  if (env_.overdamped() && !step_loaded_) {
    backend_->load_step(*system_);
    step_loaded_ = true;
  }
  const RunStatus s = backend_->run(env_, cycle_, cycles);
  cycle_ += s.cycles_done;
  if (s.bad_node != RunStatus::no_node) {
    const std::uint64_t bad_cycle = cycle_ - 1;
    throw NumericalError("the simulation became unstable: node " + std::to_string(s.bad_node) +
                             " has a non-finite (or runaway) position or velocity after cycle " +
                             std::to_string(bad_cycle) +
                             " (spring constants, collision strength or forces too large "
                             "for this drag; see docs/model.md, stability)",
                         bad_cycle, s.bad_node);
  }
  return {s.cycles_done, s.contacts, s.capped_contacts, s.neighbour_list_builds};
}

}  // namespace tsg
