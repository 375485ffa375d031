// One cycle as a sequence of launches over the bodies of bodies.h, written once for any
// executor: the device's (kernel launches into a stream that a CUDA graph captures, cuda.cu,
// the cuda backend), the host's cores' (loops shared by OpenMP, cpu.cpp, the cpu backend) and a
// serial one (loops over the launch grid, tests/backends/cuda_host_device.h).
//
// An executor provides
//   for_each(name, n, body)          body(i) for i < n, if body.active()
//   bounds(name, n, body, build)     the bounds of body(i), i < n, folded into *build
//   exclusive_scan(name, data, n, partial, body)   in place, if body.active()
#pragma once

#include "backends/cuda/bodies.h"

namespace tsg::cuda {

// The neighbour list (rebuilt when due), the contacts and the traps of a cycle.
template <class R, class Exec>
void record_contacts_and_traps(Exec& exec, const CycleData<R>& d, int parity) {
  if (d.members > 0 && d.max_radius > 0) {
    exec.for_each("begin_build", 1, BeginBuild<R>{{d}});
    exec.bounds("bounds", d.members, MemberPosition<R>{{d}, parity}, d.build);
    exec.for_each("plan_grid", 1, PlanGrid<R>{{d}});
    exec.for_each("clear_cells", d.cell_capacity + 1, ClearCells<R>{{d}});
    exec.for_each("count_cells", d.members, CountCells<R>{{d}, parity});
    exec.exclusive_scan("scan_cells", d.cell_start, d.cell_capacity + 1, d.scan_partial,
                        BuildingBody<R>{d});
    exec.for_each("scatter", d.members, ScatterMembers<R>{{d}});
    exec.for_each("sort_cells", d.cell_capacity, SortCell<R>{{d}});
    exec.for_each("gather", d.members, GatherSorted<R>{{d}, parity});
    exec.for_each("list_rows", d.members, ListRow<R>{d});
    exec.for_each("end_build", 1, EndBuild<R>{{d}});
    exec.for_each("contacts", d.members, Contacts<R>{{d}, parity});
  }
  if (d.trap_groups) exec.for_each("traps", d.trap_groups, Traps<R>{{d}, parity});
}

// One cycle of the thesis's update.
template <class R, class Exec>
void record_cycle(Exec& exec, const CycleData<R>& d, int parity) {
  record_contacts_and_traps(exec, d, parity);
  exec.for_each("integrate", d.nodes, Integrate<R>{{d}, parity});
  if (d.trap_groups) exec.for_each("clear_traps", d.trap_groups, ClearTraps<R>{{d}});
  exec.for_each("end_cycle", 1, EndCycle<R>{{d}});
}

// The first half of an overdamped cycle: every force but the free nodes' springs into
// explicit_force, and the fixed nodes' reactions and kinematic moves. The overdamped step
// (backends/overdamped.h) follows, then Displace and EndCycle.
template <class R, class Exec>
void record_explicit_forces(Exec& exec, const CycleData<R>& d, int parity) {
  record_contacts_and_traps(exec, d, parity);
  exec.for_each("explicit_forces", d.nodes, ExplicitForces<R>{{d}, parity});
  if (d.trap_groups) exec.for_each("clear_traps", d.trap_groups, ClearTraps<R>{{d}});
}

// Rewrites every neighbour row from the last build's cell list (after the row capacity grew):
// the same rows, now stored in full.
template <class R, class Exec>
void record_refill(Exec& exec, const CycleData<R>& d) {
  if (d.members > 0 && d.max_radius > 0) exec.for_each("list_rows", d.members, ListRow<R>{d, true});
}

}  // namespace tsg::cuda
