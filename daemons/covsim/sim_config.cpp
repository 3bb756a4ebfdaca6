#include "covsim/sim_config.hpp"

#include "cov/common/toml_table.hpp"
#include "covsim/sim_profiles.hpp"
#include "libcov/curve.h"

namespace cov::sim {

bool seabed_curve_known(const toml::table &root, const std::string &name, std::string *why) {
    std::string presets;
    for (const char *const *n = cov_curve_preset_names(); *n; ++n) {
        if (name == *n)
            return true;
        presets += presets.empty() ? *n : std::string(", ") + *n;
    }
    if (const toml::table *map = root["map"].as_table())
        if (const toml::table *curves = (*map)["curves"].as_table())
            if (curves->contains(name))
                return true;
    if (why)
        *why = "'" + name + "' is neither a preset (" + presets + ") nor an id of [map.curves]";
    return false;
}

SimParams load_sim_config(const toml::table &root) {
    return load_sim_daemon_config(root).params;
}

namespace {

/** A key given in degrees into a field in radians (unchanged if absent). */
void degrees(TomlTable &t, const char *key, double *rad, double lo_deg, double hi_deg) {
    double deg = rad2deg(*rad);
    t.number(key, &deg, lo_deg, hi_deg);
    *rad = deg2rad(deg);
}

/** The keys of the realistic-profile models (sim_core.hpp, second part). */
void load_profile_models(TomlTable &t, SimParams *p) {
    t.number("depth_rate_hz", &p->depth_rate_hz, 0.1, 50);
    t.number("depth_noise_std_m", &p->depth_noise_std_m, 0, 10);
    t.number("water_depth_m", &p->water_depth_m, 0.5, 11000);
    t.number("descent_rate_mps", &p->descent_rate_mps, 0, 5);
    t.number("ascent_rate_mps", &p->ascent_rate_mps, 0, 5);
    t.number("surface_time_max_s", &p->surface_time_max_s, 0, 86400);
    degrees(t, "compass_bias_abs_min_deg", &p->compass_bias_abs_min_rad, 0, 90);
    degrees(t, "compass_bias_abs_max_deg", &p->compass_bias_abs_max_rad, 0, 90);
    degrees(t, "compass_deviation_max_deg", &p->compass_deviation_max_rad, 0, 45);
    t.number("dvl_scale_err_min", &p->dvl_scale_err_min, 0, 0.4);
    t.number("dvl_scale_err_max", &p->dvl_scale_err_max, 0, 0.4);
    degrees(t, "dvl_misalign_max_deg", &p->dvl_misalign_max_rad, 0, 45);
    t.number("dvl_period_min_s", &p->dvl_period_min_s, 0, 60);
    t.number("dvl_period_max_s", &p->dvl_period_max_s, 0, 60);
    t.number("dvl_long_dropout_rate_per_s", &p->dvl_long_dropout_rate_per_s, 0, 1);
    t.number("dvl_long_dropout_min_s", &p->dvl_long_dropout_min_s, 0.1, 3600);
    t.number("dvl_long_dropout_max_s", &p->dvl_long_dropout_max_s, 0.1, 3600);
    t.boolean("dvl_surface_faults", &p->dvl_surface_faults);
    t.number("dvl_surface_lock_prob", &p->dvl_surface_lock_prob, 0, 1);
    degrees(t, "dvl_surface_rot_min_deg", &p->dvl_surface_rot_min_rad, 0, 180);
    degrees(t, "dvl_surface_rot_max_deg", &p->dvl_surface_rot_max_rad, 0, 180);
    t.number("gps_submerged_depth_min_m", &p->gps_submerged_depth_min_m, 0, 100);
    t.number("gps_submerged_depth_max_m", &p->gps_submerged_depth_max_m, 0, 100);
    t.number("clock_offset_max_s", &p->clock_offset_max_s, 0, 10);
    t.number("clock_jitter_max_s", &p->clock_jitter_max_s, 0, 1);
}

/** The injected faults (sim_core.hpp, last part). */
void load_faults(TomlTable &t, SimParams *p) {
    t.number("fault_gps_offset_m", &p->fault_gps_offset_m, -1e5, 1e5);
    int64_t n = p->fault_gps_surfacing;
    t.integer("fault_gps_surfacing", &n, 1, 100000);
    p->fault_gps_surfacing = static_cast<int>(n);
    degrees(t, "fault_compass_step_deg", &p->fault_compass_step_rad, -180, 180);
    t.number("fault_compass_step_at_s", &p->fault_compass_step_at_s, 0, 1e7);
}

} // namespace

SimDaemonConfig load_sim_daemon_config(const toml::table &root) {
    SimDaemonConfig dc;
    SimParams &p = dc.params;
    TomlTable t(root, "sim");
    // the profile first: it sets the defaults that the keys below override
    std::string profile = "default";
    t.string("profile", &profile);
    if (!profile_params(profile, &p))
        t.error("profile", "'" + profile + "' is not one of " + profile_names());
    p.origin = cov::load_origin(root);
    int64_t seed = static_cast<int64_t>(p.seed);
    t.integer("seed", &seed, 0, INT64_MAX);
    p.seed = static_cast<uint64_t>(seed);
    t.integer("start_utime", &p.start_utime, 0, INT64_MAX / 2);
    t.number("step_hz", &p.step_hz, 1, 1000);
    t.number("start_x_m", &p.start_x_m, -1e5, 1e5);
    t.number("start_y_m", &p.start_y_m, -1e5, 1e5);
    double deg = rad2deg(p.start_heading_rad);
    t.number("start_heading_deg", &deg, -360, 360);
    p.start_heading_rad = deg2rad(deg);

    t.number("speed_mps", &p.speed_mps, 0.1, 5);
    deg = rad2deg(p.max_turn_rate_rad_s);
    t.number("max_turn_rate_deg_s", &deg, 0.1, 45);
    p.max_turn_rate_rad_s = deg2rad(deg);
    t.number("heading_gain_per_s", &p.heading_gain_per_s, 0.01, 10);
    t.number("los_lookahead_m", &p.los_lookahead_m, 1, 1000);
    deg = rad2deg(p.los_max_correction_rad);
    t.number("los_max_correction_deg", &deg, 0.1, 90);
    p.los_max_correction_rad = deg2rad(deg);
    t.number("capture_radius_m", &p.capture_radius_m, 0.5, 100);
    t.number("surface_time_s", &p.surface_time_s, 0, 3600);
    t.number("dive_depth_m", &p.dive_depth_m, 0, 1000);

    t.number("current_east_mps", &p.current_east_mps, -3, 3);
    t.number("current_north_mps", &p.current_north_mps, -3, 3);
    t.number("current_cross_track_mps", &p.current_cross_track_mps, -3, 3);
    t.number("current_var_std_mps", &p.current_var_std_mps, 0, 2);
    t.number("current_tau_s", &p.current_tau_s, 1, 1e6);

    t.number("dvl_rate_hz", &p.dvl_rate_hz, 0.1, 50);
    t.number("dvl_noise_std_mps", &p.dvl_noise_std_mps, 0, 1);
    t.number("dvl_scale", &p.dvl_scale, 0.9, 1.1);
    t.number("dvl_scale_random_std", &p.dvl_scale_random_std, 0, 0.05);
    t.number("dvl_dropout_rate_per_s", &p.dvl_dropout_rate_per_s, 0, 1);
    t.number("dvl_dropout_mean_s", &p.dvl_dropout_mean_s, 0.1, 600);

    t.number("heading_rate_hz", &p.heading_rate_hz, 0.1, 50);
    deg = rad2deg(p.compass_noise_std_rad);
    t.number("compass_noise_std_deg", &deg, 0, 20);
    p.compass_noise_std_rad = deg2rad(deg);
    deg = rad2deg(p.compass_bias_rad);
    t.number("compass_bias_deg", &deg, -30, 30);
    p.compass_bias_rad = deg2rad(deg);
    deg = rad2deg(p.compass_bias_random_std_rad);
    t.number("compass_bias_random_std_deg", &deg, 0, 30);
    p.compass_bias_random_std_rad = deg2rad(deg);
    deg = rad2deg(p.compass_bias_var_std_rad);
    t.number("compass_bias_var_std_deg", &deg, 0, 30);
    p.compass_bias_var_std_rad = deg2rad(deg);
    t.number("compass_bias_tau_s", &p.compass_bias_tau_s, 1, 1e6);

    t.number("gps_rate_hz", &p.gps_rate_hz, 0.1, 20);
    t.number("gps_noise_std_m", &p.gps_noise_std_m, 0, 100);
    t.number("gps_outlier_prob", &p.gps_outlier_prob, 0, 1);
    t.number("gps_outlier_min_m", &p.gps_outlier_min_m, 0, 1e5);
    t.number("gps_outlier_max_m", &p.gps_outlier_max_m, 0, 1e5);
    t.number("truth_rate_hz", &p.truth_rate_hz, 0.1, 100);
    t.number("vehicle_heartbeat_hz", &p.vehicle_heartbeat_hz, 0.1, 100);

    t.number("box_x_m", &p.box_x_m, -1e5, 1e5);
    t.number("box_y_m", &p.box_y_m, -1e5, 1e5);
    t.number("box_width_m", &p.box_width_m, 1, 1e5);
    t.number("box_height_m", &p.box_height_m, 1, 1e5);
    t.number("track_spacing_m", &p.track_spacing_m, 1, 1e4);
    load_profile_models(t, &p);
    load_faults(t, &p);
    t.string("seabed_curve", &dc.seabed_curve);
    {
        std::string why;
        if (!seabed_curve_known(root, dc.seabed_curve, &why))
            t.error("seabed_curve", why);
    }
    t.finish();
    try {
        Sim check(p); // cross-field checks (rates vs integration step)
    } catch (const std::invalid_argument &e) {
        throw ConfigError(std::string("config: [sim] ") + e.what());
    }
    return dc;
}

} // namespace cov::sim

namespace cov {
GeoOrigin load_origin(const toml::table &root) {
    GeoOrigin o;
    TomlTable t(root, "origin");
    t.number("lat_deg", &o.lat_deg, -89, 89);
    t.number("lon_deg", &o.lon_deg, -180, 360);
    t.number("alt_m", &o.alt_m, -1000, 10000);
    t.finish();
    return o;
}
} // namespace cov
