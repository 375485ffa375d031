// Joints between two tensegrity objects through joint anchors (thesis section 4.9): anchors
// that belong to neither object, each joined to the facing end anchor sets of both. One shared
// point leaves all rotations free (ball-and-socket); two shared points leave the rotation about
// the line through them (hinge: the line across the connection; rotational: along it).
#pragma once

#include <optional>

#include "core/system.h"
#include "model/object.h"

namespace tsg {

enum class JointKind { hinge, rotational, ball_and_socket };

struct JointParams {
  JointKind kind = JointKind::ball_and_socket;
  double k = 0.1;                   // constant of every joint spring, at both ends
  std::optional<Vec3d> hinge_axis;  // hinge only; default: across the connection, along the
                                    // first anchor of b's facing set
};

// The joint anchors added. Uses the end anchor sets of a and b that face each other (the pair
// of end sets with the nearest centres); they must be apart (ParameterError otherwise).
std::vector<std::uint32_t> add_joint(System& system, const ObjectNodes& a, const ObjectNodes& b,
                                     const JointParams& p, std::uint32_t object_id);

}  // namespace tsg
