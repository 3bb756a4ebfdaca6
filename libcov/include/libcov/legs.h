/*
 * legs.h — survey-leg geometry over a workspace polygon (non-convex, with
 * keep-out holes): the survey frame, a line of the frame clipped to the
 * workspace, and the workspace's long axis (minimum-width direction).
 *
 * Survey frame "S": the local frame (frames.h) rotated to a compass heading
 * psi about a point o. A point p has
 *   along-track s = f . (p - o),  f = (sin psi,  cos psi)  (forward)
 *   cross-track c = n . (p - o),  n = (cos psi, -sin psi)  (starboard)
 * so a leg at cross-track offset d is the line {o + d n + s f}, flown in the
 * direction of psi (s increasing). c, like the sonar's y, is + to starboard.
 *
 * Clipping uses the workspace's even-odd rule over the outer ring and all
 * holes, with a boundary rule that makes every answer a limit of answers for
 * generic lines: a vertex exactly on the line counts as lying an
 * infinitesimal distance to port (c < d). Hence
 *   - a line through a vertex is cut there at most once (no double crossing);
 *   - a line along an edge gives that edge once when the workspace lies to its
 *     starboard side and not at all when it lies to port;
 *   - segments shorter than COV_LEG_MIN_M are dropped, and segments whose gap
 *     is shorter than COV_LEG_MIN_M are merged (a line through a reflex vertex
 *     or the tip of a hole is one segment, never two that touch).
 *
 * Thread safety: every function here reads its arguments only; concurrent
 * calls on the same workspace are safe.
 */
#ifndef LIBCOV_LEGS_H
#define LIBCOV_LEGS_H

#include <stddef.h>

#include "libcov/polygon.h"
#include "libcov/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Shortest segment (and gap) clipping keeps, metres: a micrometre, far below
 * any grid cell, far above the rounding of coordinates of 1e5 m. */
#define COV_LEG_MIN_M 1e-6

/* A survey frame: the local frame rotated to heading_rad about (origin). */
typedef struct cov_survey_frame {
    double origin_x_m;  /* rotation point o, local frame east, m */
    double origin_y_m;  /* rotation point o, local frame north, m */
    double heading_rad; /* compass heading of the legs (0 north, clockwise), rad */
} cov_survey_frame_t;

/* One leg piece inside the workspace: entry at s0, exit at s1 > s0 (along
 * track, m), and the same two points in the local frame. */
typedef struct cov_leg_segment {
    double s0_m, s1_m; /* along-track entry and exit, survey frame, m */
    double x0_m, y0_m; /* entry point, local frame, m */
    double x1_m, y1_m; /* exit point, local frame, m */
} cov_leg_segment_t;

/* Local (x, y) -> survey (along s, cross c). NULL not allowed. Cannot fail
 * (a non-finite input gives non-finite outputs). */
void cov_survey_from_local(const cov_survey_frame_t *f, double x_m, double y_m, double *s_m,
                           double *c_m);
/* Survey (s, c) -> local (x, y). NULL not allowed. Cannot fail. */
void cov_survey_to_local(const cov_survey_frame_t *f, double s_m, double c_m, double *x_m,
                         double *y_m);

/* Extent of the workspace's outer ring in survey frame f: the smallest
 * [s_min, s_max] x [c_min, c_max] box that holds every vertex (metres). A
 * line with offset d outside [c_min, c_max] misses the workspace. Any output
 * pointer may be NULL. COV_EINVAL: ws or f NULL, or a non-finite frame. */
cov_status_t cov_workspace_survey_extent(const cov_workspace_t *ws, const cov_survey_frame_t *f,
                                         double *s_min_m, double *s_max_m, double *c_min_m,
                                         double *c_max_m);

/*
 * Clip the line at cross-track offset offset_m of frame f (see the top of this
 * file) to the workspace: the pieces inside, in order of increasing s.
 *   ws        the workspace (outer ring and holes); not NULL
 *   f         the survey frame; not NULL, finite
 *   offset_m  cross-track offset d of the line, + starboard, m; finite
 *   out       receives up to cap segments; may be NULL when cap is 0
 *   cap       capacity of out
 *   n_out     receives the number of segments the line has (also when it
 *             exceeds cap); not NULL
 * Returns COV_OK (n_out may be 0: the line misses the workspace), COV_EINVAL
 * (NULL, non-finite), COV_ERANGE (*n_out > cap: out holds the first cap
 * segments), COV_ENOMEM (scratch for the crossings could not be allocated;
 * nothing written). The scratch (one double per vertex) is freed before the
 * function returns: call it at planning time, not per ping.
 */
cov_status_t cov_leg_clip(const cov_workspace_t *ws, const cov_survey_frame_t *f, double offset_m,
                          cov_leg_segment_t *out, size_t cap, size_t *n_out);

/*
 * The workspace's long axis: the direction of the legs that cross it in the
 * fewest lines. It is the direction of the convex hull's edge at which the
 * hull is narrowest (minimum width, rotating calipers over the outer ring's
 * hull; holes do not change the hull).
 *   heading_rad  receives the axis as a compass heading in [0, pi) (the legs
 *                may be flown either way); not NULL
 *   width_m      receives the width across it, m; may be NULL
 * Ties (within 1e-9 of the width, e.g. a square) go to the heading nearest
 * north-south. COV_EINVAL: NULL; COV_ENOMEM: the hull's scratch.
 */
cov_status_t cov_workspace_long_axis(const cov_workspace_t *ws, double *heading_rad,
                                     double *width_m);

#ifdef __cplusplus
}
#endif
#endif /* LIBCOV_LEGS_H */
