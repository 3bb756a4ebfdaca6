#include "covnav/nis_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cov::nav {

double chi2_even_cdf(double x, int m) {
    if (!(x > 0.0))
        return 0.0;
    // 1 - sum_{k<m} exp(-x/2) (x/2)^k / k!, each term in logs: for hundreds of
    // degrees of freedom exp(-x/2) underflows and the partial sum overflows
    const double h = 0.5 * x, log_h = std::log(h);
    double sum = 0.0;
    for (int k = 0; k < m; k++)
        sum += std::exp(-h + k * log_h - std::lgamma(k + 1.0));
    return std::clamp(1.0 - sum, 0.0, 1.0);
}

double chi2_even_quantile(double p, int m) {
    double lo = 0.0, hi = 2.0 * m + 10.0;
    while (chi2_even_cdf(hi, m) < p)
        hi *= 2.0;
    for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; i++) {
        const double mid = 0.5 * (lo + hi);
        (chi2_even_cdf(mid, m) < p ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

NisMonitor::NisMonitor(const NisMonitorParams &p) : p_(p) {
    if (p_.window < 1 || p_.window > 1000 || !(p_.confidence > 0.0 && p_.confidence < 1.0) ||
        !(p_.prior_count >= 0.0) || !(p_.max_factor >= 1.0))
        throw std::invalid_argument("nav: invalid NIS monitor parameters");
    nis_.assign(static_cast<size_t>(p_.window), 0.0);
    scaled_.assign(static_cast<size_t>(p_.window), 0.0);
}

void NisMonitor::add(double nis, double factor_used) {
    if (!std::isfinite(nis) || nis < 0.0)
        return;
    const size_t slot = static_cast<size_t>(n_ % p_.window);
    nis_[slot] = nis;
    scaled_[slot] = nis * std::max(1.0, factor_used);
    n_++;
    const int n = static_cast<int>(std::min<int64_t>(n_, p_.window));
    double s = 2.0 * p_.prior_count;
    for (int i = 0; i < n; i++)
        s += scaled_[static_cast<size_t>(i)];
    // chi2 of 2 (n + n0) dof; n0 rounded down (fewer dof, a smaller quantile)
    // keeps the bound at least as large as the exact one
    const int m = n + static_cast<int>(std::floor(p_.prior_count));
    const double q = chi2_even_quantile(1.0 - p_.confidence, m);
    factor_ = std::clamp(s / q, 1.0, p_.max_factor);
}

double NisMonitor::mean_nis() const {
    const int n = static_cast<int>(std::min<int64_t>(n_, p_.window));
    if (n == 0)
        return 0.0;
    double s = 0.0;
    for (int i = 0; i < n; i++)
        s += nis_[static_cast<size_t>(i)];
    return s / n;
}

} // namespace cov::nav
