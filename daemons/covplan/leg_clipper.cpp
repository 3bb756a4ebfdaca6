// leg_clipper.cpp - see leg_clipper.hpp.
#include "leg_clipper.hpp"

#include <algorithm>
#include <cmath>

namespace cov {

LegClipper::LegClipper(const LegGeometry &legs, const cov_workspace_t *ws, double reach_m)
    : legs_(legs), ws_(ws), reach_m_(reach_m) {}

std::vector<LegSpan> LegClipper::inside(double offset_m) const {
    constexpr size_t kCap = 64; // pieces of one line: far more than a survey area has
    cov_leg_segment_t seg[kCap];
    size_t n = 0;
    std::vector<LegSpan> out;
    if (cov_leg_clip(ws_, &legs_.frame(), offset_m, seg, kCap, &n) != COV_OK)
        return out; // too many pieces or no memory: treated as a miss (the reach search)
    for (size_t i = 0; i < n; i++)
        out.push_back(LegSpan{seg[i].s0_m, seg[i].s1_m});
    return out;
}

LegSpan LegClipper::compute_span(double d) const {
    const LegSpan full = legs_.full_span();
    std::vector<LegSpan> in = inside(d);
    if (in.empty()) { // the workspace within reach of the line: lines across it
        const int n = static_cast<int>(std::ceil(2 * reach_m_ / kSampleStep_m));
        for (int k = 0; k <= n; k++) {
            const std::vector<LegSpan> at = inside(d - reach_m_ + k * kSampleStep_m);
            in.insert(in.end(), at.begin(), at.end());
        }
    }
    if (in.empty())
        return full;
    double y0 = INFINITY, y1 = -INFINITY;
    for (const LegSpan &p : in) {
        y0 = std::min(y0, p.y0_m);
        y1 = std::max(y1, p.y1_m);
    }
    return LegSpan{std::max(full.y0_m, y0 - legs_.run_in_m()),
                   std::min(full.y1_m, y1 + legs_.run_in_m())};
}

LegSpan LegClipper::line_span(double d) const {
    const auto it = spans_.find(d);
    if (it != spans_.end())
        return it->second;
    const LegSpan s = compute_span(d);
    spans_.emplace(d, s);
    return s;
}

std::vector<LegSpan> LegClipper::pieces(double d, const LegSpan &span) const {
    std::vector<LegSpan> out;
    for (const LegSpan &p : inside(d)) {
        const double y0 = std::max(span.y0_m, p.y0_m - legs_.run_in_m());
        const double y1 = std::min(span.y1_m, p.y1_m + legs_.run_in_m());
        if (!(y1 > y0))
            continue; // the piece lies outside the span (a partial leg elsewhere)
        if (!out.empty() && y0 <= out.back().y1_m)
            out.back().y1_m = std::max(out.back().y1_m, y1); // extensions overlap: one leg
        else
            out.push_back(LegSpan{y0, y1});
    }
    if (out.empty())
        out.push_back(span); // a line outside the workspace: its span (line_span())
    return out;
}

} // namespace cov
