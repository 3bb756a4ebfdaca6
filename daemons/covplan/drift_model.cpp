// drift_model.cpp - see drift_model.hpp.
#include "drift_model.hpp"

#include <algorithm>
#include <cmath>

namespace cov {

DriftModel::DriftModel(const LegGeometry &legs, double sigma0_m, double growth, double reach_m)
    : legs_(legs), sigma0_m_(sigma0_m), growth_(growth), reach_m_(reach_m) {}

double DriftModel::sigma_at(double s_m) const {
    const double g = growth_ * s_m;
    return std::sqrt(sigma0_m_ * sigma0_m_ + g * g);
}

double DriftModel::offset_m(bool north, int b) const {
    const Profile &d = dir_[north ? 0 : 1];
    return d.n > 0 ? d.mean[static_cast<size_t>(b)] : 0.0;
}

double DriftModel::sigma_m(bool north, int b) const {
    const Profile &d = dir_[north ? 0 : 1];
    const double model = sigma_at((b + 0.5) * legs_.length_m() / kBands);
    if (d.n < 2)
        return model; // one observation says nothing of the variability
    // observed track-to-track variability, never below the start uncertainty
    return std::max(sigma0_m_, std::sqrt(d.var[static_cast<size_t>(b)] + sigma0_m_ * sigma0_m_));
}

int DriftModel::band_at(double s_m) const {
    return std::min(kBands - 1, std::max(0, static_cast<int>(s_m / legs_.length_m() * kBands)));
}

void DriftModel::observe(const std::vector<cov_pose_sample_t> &smoothed, double offset_m,
                         bool north, const LegSpan &span) {
    const double ys = span.y0_m, ye = span.y1_m;
    std::vector<double> sum(kBands, 0.0), cnt(kBands, 0.0);
    for (const auto &p : smoothed) {
        if (p.y_m < ys || p.y_m >= ye)
            continue;
        const int b = band_at(north ? p.y_m - ys : ye - p.y_m);
        const double e = p.x_m - offset_m;
        if (std::fabs(e) > 3.0 * reach_m_)
            continue; // not on this track
        sum[static_cast<size_t>(b)] += e;
        cnt[static_cast<size_t>(b)] += 1;
    }
    fold(&dir_[north ? 0 : 1], sum, cnt);
}

void DriftModel::fold(Profile *d, const std::vector<double> &sum, const std::vector<double> &cnt) {
    if (d->mean.empty()) {
        d->mean.assign(kBands, 0.0);
        d->var.assign(kBands, 0.0);
    }
    bool any = false;
    for (size_t i = 0; i < static_cast<size_t>(kBands); i++) {
        if (cnt[i] <= 0)
            continue;
        any = true;
        const double e = sum[i] / cnt[i];
        if (d->n == 0) {
            d->mean[i] = e;
        } else { // running mean and mean squared deviation from the prediction
            const double dev = e - d->mean[i];
            d->var[i] = (d->var[i] * (d->n - 1) + dev * dev) / d->n;
            d->mean[i] += dev / (d->n + 1);
        }
    }
    if (any)
        d->n++;
}

} // namespace cov
