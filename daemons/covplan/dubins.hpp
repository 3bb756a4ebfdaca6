// dubins.hpp - the shortest path between two poses at a minimum turn radius
// (Dubins 1957): of the six words LSL, RSR, LSR, RSL, RLR, LRL (L: an arc
// turning to port, R: to starboard, S: a straight), the shortest.
//
// Headings are compass headings (libcov/frames.h: 0 = north, clockwise,
// x east, y north). The planner costs turns and transits with it: the vehicle
// (covsim) turns at most at max_turn_rate_rad_s at its speed, so its radius is
// speed / rate (14.3 m by default) and no path it flies between two poses is
// shorter than this one. Why not OMPL's DubinsStateSpace:
// docs/planning-dubins.md.
//
// Pure functions: no allocation (except dubins_points), no I/O, thread-safe.
#ifndef COV_COVPLAN_DUBINS_HPP
#define COV_COVPLAN_DUBINS_HPP

#include <vector>

namespace cov {

/// A pose in the local frame.
struct Pose2 {
    double x_m = 0, y_m = 0; ///< east, north (m)
    double heading_rad = 0;  ///< compass heading (0 = north, clockwise)
};

/// The words, in the order of DubinsPath::word.
enum DubinsWord { kLSL = 0, kRSR = 1, kLSR = 2, kRSL = 3, kRLR = 4, kLRL = 5 };

/// "LSL", ... for a word 0..5, "?" otherwise.
const char *dubins_word_name(int word);

struct DubinsPath {
    double length_m = 0; ///< total length (m); 0 and word -1 when no path (bad input)
    int word = -1;       ///< 0..5 = LSL, RSR, LSR, RSL, RLR, LRL
    /// Each segment's length (m): the arcs' r * angle, the straight's length;
    /// sum = length_m.
    double segment_m[3] = {0, 0, 0};
    double radius_m = 0; ///< the radius it was computed for (m)
};

/// The shortest path from `from` to `to` at turn radius radius_m (> 0).
/// Ties go to the lower word. Non-finite input or radius_m <= 0: word -1,
/// length 0.
DubinsPath dubins_shortest(const Pose2 &from, const Pose2 &to, double radius_m);

/// The pose after flying the first s_m (clamped to [0, length]) of path p
/// from `from` (for pictures and checks).
Pose2 dubins_pose_at(const Pose2 &from, const DubinsPath &p, double s_m);

/// Poses every step_m (> 0) along p from `from`, both ends included; empty
/// for a path with word -1.
std::vector<Pose2> dubins_points(const Pose2 &from, const DubinsPath &p, double step_m);

} // namespace cov

#endif // COV_COVPLAN_DUBINS_HPP
