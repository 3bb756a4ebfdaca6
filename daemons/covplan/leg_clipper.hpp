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
// consecutive tracks. The scorer predicts a pass over the whole span, also
// across a hole: the cells beside a hole narrower than the swath may be
// predicted looked at by the part of the line not flown; the map, never the
// prediction, decides the stop rule and the gap revisits.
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
