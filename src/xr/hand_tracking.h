// XR_EXT_hand_tracking's 26 joint locations (room space, metres) -> our HandSkeleton in the
// hands' tracking space (interact/hand_skeleton.h uses the same joint order). The hands'
// tracking space is the scene's placement at its first value: tracking = metres_per_unit at the
// start x the placement's scene coordinates, so the scene's HandConfig (scale = 1 /
// metres_per_unit at the start, origin 0) puts every joint where the headset shows it, however
// the user has moved, turned or scaled the scene since.
#pragma once

#include <openxr/openxr.h>

#include "interact/tracking.h"
#include "xr/room.h"

namespace tsg {

// The joint a missing joint borrows from: towards the wrist along its finger (a metacarpal's is
// the wrist, the wrist's the palm, the palm's the wrist).
HandJoint parent_joint(HandJoint joint);

// A hand whose palm or wrist position is not valid (or `active` false) is lost: the last
// skeleton, tracked = false. Otherwise each joint whose position is not valid keeps its offset
// from its nearest valid ancestor in the last skeleton (a joint never seen sits on that
// ancestor); an invalid orientation is the ancestor's; radii from the runtime (the last one, or
// the ancestor's, where the position is not valid).
TrackedHand to_tracked_hand(const XrHandJointLocationEXT (&joints)[XR_HAND_JOINT_COUNT_EXT],
                            bool active, const RoomPlacement& now, double start_metres_per_unit,
                            const HandSkeleton& last);

}  // namespace tsg
