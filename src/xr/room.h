// Where the scene sits in the room (docs/vr.md): room metres = offset + R_yaw(metres_per_unit x
// scene), R_yaw a turn about the room's vertical. Its first value (a scene's hands table, a
// magnification, or the scene fitted to a metre), recentring in front of the user, and the
// grips' manipulation: one grip held drags the scene, both grips move, turn and scale it about
// their midpoint.
#pragma once

#include <optional>
#include <vector>

#include "core/pose.h"
#include "interact/particle_hand.h"
#include "view/matrix.h"

namespace tsg {

// Where the scene's centre (or the hands table's tracking origin) starts, room metres: in front
// of a user standing at the origin and looking along -z, at a table's height.
inline constexpr Vec3d table_point{0, 1.3, -0.6};

struct RoomPlacement {
  double metres_per_unit = 1;  // room metres per simulation length
  double yaw = 0;              // radians about the room's +y
  Vec3d offset{};              // room position of the scene's origin

  Vec3d to_room(Vec3d scene) const;
  Vec3d to_scene(Vec3d room) const;
  Quat orientation_in_scene(const Quat& room) const;  // turned into the scene's axes
  Mat4 matrix() const;                                // scene -> room, column-major
};

// The hands table's mapping (simulation = origin + scale x tracking), its tracking origin at
// `at`: hands recorded for the desktop reach the same places in the room.
RoomPlacement hands_placement(const HandConfig& hands, Vec3d at = table_point);
// The points' bounding box centred at `at`, its longest side `length_m` long.
RoomPlacement fitted_placement(const std::vector<Vec3d>& points, double length_m = 1,
                               Vec3d at = table_point);
// A magnification (room metres per real metre, e.g. 4e5: a 2.4 um microtubule 0.96 m long) of
// a scene whose length unit is `length_m` metres, the points' centre at `at`.
RoomPlacement magnified_placement(const std::vector<Vec3d>& points, double magnification,
                                  double length_m, Vec3d at = table_point);

// The same placement turned and moved so that the scene point `centre` lies `distance_m` in
// front of the head (horizontally) and 0.3 m below it, facing the user.
RoomPlacement recentred(const RoomPlacement& p, Vec3d centre, const Pose& head,
                        double distance_m = 0.5);

// The grips held now and the frame before (room positions; empty: not held).
struct Grips {
  std::optional<Vec3d> left, right;
};
// One frame of manipulation: a grip held in both frames drags the scene along; two grips held
// in both move its midpoint with theirs, turn it by the turn of the line between them about the
// vertical and scale it by the change of their distance (each frame's scale change limited to
// 0.5..2, and no turn or scale when the grips are within 1 cm).
RoomPlacement manipulated(const RoomPlacement& p, const Grips& before, const Grips& now);

}  // namespace tsg
