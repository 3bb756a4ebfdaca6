#include "covnav/nav_config.hpp"

#include "cov/common/toml_table.hpp"

namespace cov::nav {

namespace {
void deg_key(TomlTable &t, const char *key, double *rad, double lo_deg, double hi_deg) {
    double d = rad2deg(*rad);
    t.number(key, &d, lo_deg, hi_deg);
    *rad = deg2rad(d);
}
void int_key(TomlTable &t, const char *key, int *v, int lo, int hi) {
    int64_t n = *v;
    t.integer(key, &n, lo, hi);
    *v = static_cast<int>(n);
}
GeoOrigin origin_of(const toml::table &root) {
    GeoOrigin o;
    TomlTable t(root, "origin");
    t.number("lat_deg", &o.lat_deg, -89, 89);
    t.number("lon_deg", &o.lon_deg, -180, 360);
    t.number("alt_m", &o.alt_m, -1000, 10000);
    t.finish();
    return o;
}
} // namespace

NavConfig load_nav_config(const toml::table &root) {
    NavConfig c;
    c.origin = origin_of(root);
    NavParams &p = c.params;
    TomlTable t(root, "nav");
    t.number("dvl_noise_std_mps", &p.dvl_noise_std_mps, 1e-4, 1);
    t.number("dvl_noise_floor_mps", &p.dvl_noise_floor_mps, 0, 1);
    deg_key(t, "heading_noise_std_deg", &p.heading_noise_std_rad, 0.01, 30);
    deg_key(t, "heading_noise_floor_deg", &p.heading_noise_floor_rad, 0, 30);
    t.number("heading_timeout_s", &p.heading_timeout_s, 0.01, 60);
    deg_key(t, "stale_heading_std_deg", &p.stale_heading_std_rad, 0.1, 180);
    t.number("gps_noise_std_m", &p.gps_noise_std_m, 0.01, 1000);
    t.number("gps_noise_floor_m", &p.gps_noise_floor_m, 0, 1000);
    t.number("gps_gate_chi2", &p.gps_gate_chi2, 1, 1e4);
    t.number("gps_max_lag_s", &p.gps_max_lag_s, 0, 10);
    t.number("gps_max_depth_m", &p.gps_max_depth_m, 0, 100);
    t.number("depth_timeout_s", &p.depth_timeout_s, 0.01, 3600);
    deg_key(t, "init_bias_std_deg", &p.init_bias_std_rad, 0.01, 180);
    deg_key(t, "init_deviation_std_deg", &p.init_deviation_std_rad, 0, 90);
    t.number("init_scale_std", &p.init_scale_std, 1e-5, 0.4);
    deg_key(t, "misalignment_std_deg", &p.misalignment_std_rad, 0, 28);
    t.number("bias_rw_rad_per_sqrt_s", &p.bias_rw_rad_per_sqrt_s, 1e-9, 0.05);
    t.number("deviation_rw_rad_per_sqrt_s", &p.deviation_rw_rad_per_sqrt_s, 0, 0.05);
    t.number("scale_rw_per_sqrt_s", &p.scale_rw_per_sqrt_s, 1e-9, 0.05);
    t.number("pos_rw_m_per_sqrt_s", &p.pos_rw_m_per_sqrt_s, 1e-6, 5);
    t.number("dvl_timeout_s", &p.dvl_timeout_s, 0.01, 60);
    t.number("period_timeout_factor", &p.period_timeout_factor, 1, 20);
    t.number("dropout_vel_std_mps", &p.dropout_vel_std_mps, 1e-3, 5);
    t.number("surface_drift_std_mps", &p.surface_drift_std_mps, 1e-3, 5);
    t.number("helm_speed_rel_std", &p.helm_speed_rel_std, 0, 2);
    t.number("current_rw_mps_per_sqrt_s", &p.current_rw_mps_per_sqrt_s, 0, 0.5);
    t.number("current_init_std_mps", &p.current_init_std_mps, 0, 5);
    t.number("current_change_std_mps", &p.current_change_std_mps, 0, 5);
    t.boolean("dvl_at_surface", &p.dvl_at_surface);
    t.number("max_speed_mps", &p.max_speed_mps, 0.1, 50);
    t.number("max_dvl_gap_s", &p.max_dvl_gap_s, 0.1, 3600);
    t.number("nav_rate_hz", &p.nav_rate_hz, 0.01, 1000);
    t.number("trajectory_rate_hz", &p.trajectory_rate_hz, 0.01, 1000);
    t.number("window_merge_s", &p.window_merge_s, 0, 3600);
    t.number("window_republish_s", &p.window_republish_s, 0, 3600);
    t.number("aided_timeout_s", &p.aided_timeout_s, 0, 1e6);
    t.integer("window_capacity", &p.window_capacity, 16, 1 << 22);
    t.number("min_dive_s", &p.min_dive_s, 0, 86400);
    int_key(t, "nis_window", &p.nis_window, 1, 1000);
    t.number("nis_confidence", &p.nis_confidence, 0.5, 0.999);
    t.number("nis_prior_count", &p.nis_prior_count, 0, 1000);
    t.number("max_inflation", &p.max_inflation, 1, 1e4);
    int_key(t, "reset_fixes", &p.reset_fixes, 2, 100);
    int_key(t, "init_fixes", &p.init_fixes, 1, 20);
    t.finish();
    try {
        validate(p);
    } catch (const std::invalid_argument &e) {
        throw ConfigError(std::string("config: [nav] ") + e.what());
    }
    return c;
}

} // namespace cov::nav
