// map_leg.cpp - see map_leg.hpp.
#include "map_leg.hpp"

#include <cmath>

namespace cov {
namespace {

// The samples of an open leg from which its new part [a_done_m, last) can be
// applied, and `last`. The pass keeps the records (samples advancing along
// the axis); a suffix starting at a record keeps the same records after it,
// so every cell of the range is interpolated between the same two samples
// with the same doubles, and the suffix's band (its samples' cross-track
// extent, largest sigma and smallest heading cosine) still holds every cell
// the range can look at: the result is bit for bit that of the whole leg
// (while the heading cosine stays above the pass's 0.25 floor). `last` is
// the largest along-track coordinate, i.e. the last record's, as
// cov_pass_span_m gives.
size_t suffix_start(Leg &leg, double *last) {
    const cov_pose_sample_t *s = leg.samples.data();
    const size_t n = leg.samples.size();
    for (; leg.rec_scanned < n; leg.rec_scanned++) {
        const cov_pose_sample_t &p = s[leg.rec_scanned];
        const double a = cov_pass_along_m(&leg.axis, p.x_m, p.y_m);
        if (leg.recs.empty() || a > leg.rec_max_m) {
            leg.recs.push_back(leg.rec_scanned);
            leg.rec_max_m = a;
        }
    }
    auto along = [&](size_t i) { return cov_pass_along_m(&leg.axis, s[i].x_m, s[i].y_m); };
    while (leg.rec_from + 1 < leg.recs.size() && along(leg.recs[leg.rec_from + 1]) <= leg.a_done_m)
        leg.rec_from++;
    *last = leg.rec_max_m;
    return leg.recs[leg.rec_from];
}

} // namespace

const cov_lookmodel_t *LookModels::get(const std::string &curve) {
    auto it = models_.find(curve);
    if (it != models_.end())
        return it->second.get();
    auto cv = curves_.find(curve);
    if (cv == curves_.end())
        return nullptr;
    cov_lookmodel_t *lm = nullptr;
    if (cov_lookmodel_create(cv->second.get(), &levels_, &lm) != COV_OK)
        return nullptr;
    models_[curve].reset(lm);
    return lm;
}

cov_status_t apply_leg(cov_grid_t *g, LookModels &models, Leg &leg, bool all, bool suffix_exact) {
    const cov_lookmodel_t *lm = models.get(leg.curve);
    if (!lm || leg.samples.size() < 2)
        return COV_OK;
    const cov_pose_sample_t *s = leg.samples.data();
    size_t n = leg.samples.size();
    double first = 0, last = 0;
    if (all || !suffix_exact) {
        const cov_status_t st = cov_pass_span_m(s, n, &leg.axis, &first, &last);
        if (st != COV_OK)
            return st;
    } else {
        const size_t i0 = suffix_start(leg, &last);
        s += i0;
        n -= i0;
    }
    const double from = all ? -INFINITY : leg.a_done_m;
    const double to = all ? leg.a_done_m : last;
    const cov_status_t st = cov_pass_apply_range(g, lm, s, n, &leg.axis, from, to, nullptr);
    if (!all && st == COV_OK)
        leg.a_done_m = last;
    return st;
}

} // namespace cov
