// leg_geometry.hpp - candidate generation: where a survey leg at offset d runs.
//
// The planner works in the survey frame of libcov/legs.h: the local frame
// rotated to the legs' heading psi about the local origin. In every planner
// type below "x" is the cross-track coordinate c (+ starboard of a leg flown
// along psi) and "y" the along-track coordinate s; "north" means flown along
// psi (s increasing), "south" against it. At psi = 0 the survey frame is the
// local frame itself, bit for bit (legs.h: exact sin and cos at multiples of
// 90 deg), so north-south legs are what they always were.
//
// A full leg crosses the workspace's survey-frame extent, run_in_m beyond it
// at both ends so the vehicle is settled when it enters it. A partial leg (a
// gap revisit, the cleanup) covers only an along-track extent [y_lo, y_hi]
// plus run_in_m at both ends, clipped to the full leg. A leg starts at the end
// nearer the vehicle. Candidate offsets are snapped to survey-grid column
// centres, since the scorer (pass_scorer.hpp) works on survey-grid columns.
//
// Where a line meets the workspace polygon (its pieces, keep-out holes) is
// leg_clipper.hpp's job.
#ifndef COV_COVPLAN_LEG_GEOMETRY_HPP
#define COV_COVPLAN_LEG_GEOMETRY_HPP

#include <vector>

#include "libcov/cov.h"

namespace cov {

/// A leg's end points (m, survey frame: x cross-track, y along-track, unless
/// a caller converted them) and direction of travel.
struct PlannedLeg {
    double offset_m = 0; ///< d: the leg's cross-track offset c
    double start_x_m = 0, start_y_m = 0, end_x_m = 0, end_y_m = 0;
    bool north = true; ///< along the survey heading (else against it)
};

/// The along-track interval a leg runs over (m, survey frame): y0_m < y1_m.
struct LegSpan {
    double y0_m = 0; ///< the end at smaller s
    double y1_m = 0; ///< the end at larger s
    double length_m() const { return y1_m - y0_m; }
};

class LegGeometry {
  public:
    /// bounds: the workspace's extent in the survey frame of heading_rad (m);
    /// run_in_m >= 0.
    LegGeometry(double xmin_m, double ymin_m, double xmax_m, double ymax_m, double run_in_m,
                double heading_rad = 0.0);
    /// The legs over ws at heading_rad: its survey-frame extent.
    static LegGeometry of_workspace(const cov_workspace_t *ws, double heading_rad, double run_in_m);

    double xmin_m() const { return xmin_; }
    double xmax_m() const { return xmax_; }
    double ymin_m() const { return ymin_; }
    double ymax_m() const { return ymax_; }
    double run_in_m() const { return run_in_; }
    const cov_survey_frame_t &frame() const { return frame_; }
    /// Local (east, north) <-> survey (c as x, s as y), m.
    void to_local(double c_m, double s_m, double *x_m, double *y_m) const;
    void from_local(double x_m, double y_m, double *c_m, double *s_m) const;
    /// The leg with its end points in the local frame.
    PlannedLeg leg_to_local(const PlannedLeg &survey_leg) const;
    /// The southern / northern end of every leg (m).
    double south_end_m() const { return ymin_ - run_in_; }
    double north_end_m() const { return ymax_ + run_in_; }
    /// A full leg's length (m).
    double length_m() const { return (ymax_ - ymin_) + 2 * run_in_; }
    /// The span of a full leg.
    LegSpan full_span() const { return LegSpan{south_end_m(), north_end_m()}; }
    /// The span of a partial leg over [y_lo_m, y_hi_m]: run_in_m beyond it at
    /// both ends, clipped to the full leg (the full leg if y_lo_m > y_hi_m).
    LegSpan span_over(double y_lo_m, double y_hi_m) const;
    /// Whether a full leg begun from a vehicle at northing vy_m heads north
    /// (its southern end is the nearer, ties north).
    bool heads_north_from(double vy_m) const { return heads_north(full_span(), vy_m); }
    /// The same for a leg over span.
    static bool heads_north(const LegSpan &span, double vy_m);
    /// The full leg at offset d flown from a vehicle at northing vy_m.
    PlannedLeg leg_at(double offset_m, double vy_m) const;
    /// The leg over span at offset d, heading north or south.
    static PlannedLeg leg_on(double offset_m, const LegSpan &span, bool north);
    /// Offsets lo, lo + step, ... <= hi (+1e-9), each snapped to the centre of
    /// its grid column; step > 0.
    static std::vector<double> offsets(const cov_grid_config_t &grid, double lo_m, double hi_m,
                                       double step_m);
    /// x snapped to the centre of its grid column.
    static double snap_m(const cov_grid_config_t &grid, double x_m);

  private:
    double xmin_, ymin_, xmax_, ymax_, run_in_;
    cov_survey_frame_t frame_{};
};

/// heading_rad folded into [0, pi): a leg and its reverse are the same line.
double survey_axis_rad(double heading_rad);

} // namespace cov

#endif // COV_COVPLAN_LEG_GEOMETRY_HPP
