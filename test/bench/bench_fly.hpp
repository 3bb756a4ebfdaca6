// bench_fly.hpp - the benchmarks' flown leg: a planner decision's leg flown
// exactly along its line, sampled every 1.5 m, cross-track std 2 m growing
// 0.5 % of the distance (no navigation).
#ifndef COV_TEST_BENCH_FLY_HPP
#define COV_TEST_BENCH_FLY_HPP

#include <cmath>
#include <vector>

#include "libcov/cov.h"
#include "plan_types.hpp"

namespace bench {

inline void fly_decision(cov_grid_t *g, const cov_lookmodel_t *lm, const cov::PlanDecision &d) {
    std::vector<cov_pose_sample_t> s;
    const double len = std::fabs(d.end_y_m - d.start_y_m), dir = d.end_y_m > d.start_y_m ? 1 : -1;
    for (double a = 0; a <= len; a += 1.5) {
        cov_pose_sample_t p{};
        p.utime = static_cast<int64_t>(a / 1.5 * 1e6) + 1;
        p.x_m = d.start_x_m;
        p.y_m = d.start_y_m + dir * a;
        p.heading_rad = dir > 0 ? 0.0 : M_PI;
        const double sd = std::hypot(2.0, 0.005 * a);
        p.cov_xx_m2 = p.cov_yy_m2 = sd * sd;
        s.push_back(p);
    }
    cov_pass_stats_t st{};
    cov_pass_apply(g, lm, s.data(), s.size(), &st);
}

} // namespace bench

#endif // COV_TEST_BENCH_FLY_HPP
