// leg_clipper.hpp - where a survey line meets the workspace polygon (outer
// ring, keep-out holes; libcov/legs.h cov_leg_clip), in the survey frame of
// leg_geometry.hpp.
//
// The span of a line at offset d (line_span()): from run_in_m before its
// first piece inside the workspace to run_in_m after its last, within the
// full leg. A line that misses the workspace (an edge track just outside it,
// a corner of a turned polygon) flies the along-track extent of the workspace
// within reach_m of it instead (sampled across at kSampleStep_m), plus the
// run-in; a line with no workspace within reach, the full leg. The scorer
// (pass_scorer.hpp) predicts a pass over this span, so it predicts the leg
// the vehicle flies.
//
// The pieces of a leg (pieces()): its span cut where the line crosses a hole
// or a notch of the workspace, each piece extended by run_in_m (into the
// hole: the helm settles on the line there; covmap maps only straight legs),
// pieces whose extensions overlap merged. PlanCore flies the pieces as
// consecutive tracks, and the scorer predicts looks from the pieces only
// (measured on the L of test/plan/test_plan_geometry.cpp: predicting the whole
// span across a 40 m hole left a swept strip at 0.9848 < w_avg).
//
// Spans are cached per offset (offsets are snapped to survey-grid cells, so
// the same few hundred recur). Not thread-safe; no I/O; never throws.
#ifndef COV_COVPLAN_LEG_CLIPPER_HPP
#define COV_COVPLAN_LEG_CLIPPER_HPP

#include <map>
#include <vector>

#include "leg_geometry.hpp"
#include "libcov/cov.h"

namespace cov {

class LegClipper {
  public:
    static constexpr double kSampleStep_m = 0.5; ///< across-track step of the reach search

    /// ws is borrowed and must outlive the clipper; reach_m >= 0.
    LegClipper(const LegGeometry &legs, const cov_workspace_t *ws, double reach_m);

    /// The span the line at offset d flies (see the top of this file).
    LegSpan line_span(double offset_m) const;
    /// span (inside line_span(d)) cut into the pieces flown, in increasing y.
    std::vector<LegSpan> pieces(double offset_m, const LegSpan &span) const;

  private:
    /// The line's pieces inside the workspace (along-track, m), maybe none.
    std::vector<LegSpan> inside(double offset_m) const;
    LegSpan compute_span(double offset_m) const;

    LegGeometry legs_;
    const cov_workspace_t *ws_;
    double reach_m_;
    mutable std::map<double, LegSpan> spans_; ///< line_span() per offset
};

} // namespace cov

#endif // COV_COVPLAN_LEG_CLIPPER_HPP
