// nav_convert.cpp - see nav_convert.hpp.
#include "cov/wire/nav_convert.hpp"

#include <cstddef>

namespace cov::nav {

cov::nav_t to_nav_msg(const NavEstimate &e) {
    cov::nav_t m;
    m.utime = e.utime;
    m.x_m = e.x(kX);
    m.y_m = e.x(kY);
    m.heading_rad = e.heading_rad;
    m.pos_cov[0] = e.P(kX, kX);
    m.pos_cov[1] = e.P(kX, kY);
    m.pos_cov[2] = e.P(kY, kX);
    m.pos_cov[3] = e.P(kY, kY);
    m.heading_var_rad2 = e.heading_var_rad2;
    m.vel_east_mps = e.vel_east_mps;
    m.vel_north_mps = e.vel_north_mps;
    m.n_state = kStateDim;
    m.state.assign(e.x.data(), e.x.data() + kStateDim);
    m.n_cov = kStateDim * kStateDim;
    m.cov.resize(kStateDim * kStateDim);
    for (int r = 0; r < kStateDim; ++r)
        for (int c = 0; c < kStateDim; ++c)
            m.cov[static_cast<size_t>(r * kStateDim + c)] = e.P(r, c);
    m.status = static_cast<int8_t>(e.status);
    m.last_fix_utime = e.last_fix_utime;
    m.window_id = e.window_id;
    return m;
}

cov::nav_trajectory_t to_trajectory_msg(const Trajectory &t) {
    cov::nav_trajectory_t m;
    m.utime = t.utime;
    m.window_id = t.window_id;
    m.window_start_utime = t.window_start_utime;
    m.window_end_utime = t.window_end_utime;
    m.smoothed = t.smoothed;
    m.fix_x_m = t.fix_x_m;
    m.fix_y_m = t.fix_y_m;
    m.fix_test_ratio = t.fix_test_ratio;
    m.n_samples = t.n_samples;
    m.samples.resize(static_cast<size_t>(t.n_samples));
    for (int i = 0; i < t.n_samples; ++i) {
        const PoseSample &p = t.samples[i];
        cov::nav_sample_t &s = m.samples[static_cast<size_t>(i)];
        s.utime = p.utime;
        s.x_m = p.x_m;
        s.y_m = p.y_m;
        s.heading_rad = p.heading_rad;
        for (int k = 0; k < 4; ++k)
            s.pos_cov[k] = p.pos_cov[k];
        s.heading_var_rad2 = p.heading_var_rad2;
    }
    return m;
}

} // namespace cov::nav
