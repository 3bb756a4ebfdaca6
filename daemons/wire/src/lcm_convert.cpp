#include "cov/wire/lcm_convert.hpp"

#include <cov/coverage_resync_t.hpp>
#include <cov/coverage_status_t.hpp>

#include <cstddef>
#include <cstdint>

#include <cov/coverage_tile_t.hpp>
#include <cov/nav_t.hpp>
#include <cov/nav_trajectory_t.hpp>

namespace cov {

dvl_t to_lcm(const DvlSample &s) {
    dvl_t m;
    m.utime = s.utime;
    m.forward_mps = s.forward_mps;
    m.starboard_mps = s.starboard_mps;
    m.down_mps = s.down_mps;
    m.valid = s.valid;
    m.fom_mps = s.fom_mps;
    m.altitude_m = s.altitude_m;
    return m;
}

heading_t to_lcm(const HeadingSample &s) {
    heading_t m;
    m.utime = s.utime;
    m.heading_rad = s.heading_rad;
    m.std_rad = s.std_rad;
    return m;
}

gps_t to_lcm(const GpsSample &s) {
    gps_t m;
    m.utime = s.utime;
    m.lat_deg = s.lat_deg;
    m.lon_deg = s.lon_deg;
    m.alt_m = s.alt_m;
    m.h_std_m = s.h_std_m;
    m.fix_quality = s.fix_quality;
    m.num_sats = s.num_sats;
    return m;
}

depth_t to_lcm(const DepthSample &s) {
    depth_t m;
    m.utime = s.utime;
    m.depth_m = s.depth_m;
    m.std_m = s.std_m;
    return m;
}

vehicle_t to_lcm(const VehicleSample &s) {
    vehicle_t m;
    m.utime = s.utime;
    m.event = static_cast<int8_t>(s.event);
    m.mode = static_cast<int8_t>(s.mode);
    m.track_id = s.track_id;
    m.depth_m = s.depth_m;
    m.speed_mps = s.speed_mps;
    return m;
}

track_t to_lcm(const TrackCommand &s) {
    track_t m;
    m.utime = s.utime;
    m.track_id = s.track_id;
    m.start_x_m = s.start_x_m;
    m.start_y_m = s.start_y_m;
    m.end_x_m = s.end_x_m;
    m.end_y_m = s.end_y_m;
    m.speed_mps = s.speed_mps;
    m.reason = s.reason;
    return m;
}

truth_t to_lcm(const TruthSample &s) {
    truth_t m;
    m.utime = s.utime;
    m.x_m = s.x_m;
    m.y_m = s.y_m;
    m.heading_rad = s.heading_rad;
    m.vel_east_mps = s.vel_east_mps;
    m.vel_north_mps = s.vel_north_mps;
    m.current_east_mps = s.current_east_mps;
    m.current_north_mps = s.current_north_mps;
    m.compass_bias_rad = s.compass_bias_rad;
    m.dvl_scale = s.dvl_scale;
    m.cross_track_m = s.cross_track_m;
    m.track_id = s.track_id;
    return m;
}

DvlSample from_lcm(const dvl_t &m) {
    DvlSample s;
    s.utime = m.utime;
    s.forward_mps = m.forward_mps;
    s.starboard_mps = m.starboard_mps;
    s.down_mps = m.down_mps;
    s.valid = m.valid;
    s.fom_mps = m.fom_mps;
    s.altitude_m = m.altitude_m;
    return s;
}

HeadingSample from_lcm(const heading_t &m) {
    HeadingSample s;
    s.utime = m.utime;
    s.heading_rad = m.heading_rad;
    s.std_rad = m.std_rad;
    return s;
}

GpsSample from_lcm(const gps_t &m) {
    GpsSample s;
    s.utime = m.utime;
    s.lat_deg = m.lat_deg;
    s.lon_deg = m.lon_deg;
    s.alt_m = m.alt_m;
    s.h_std_m = m.h_std_m;
    s.fix_quality = m.fix_quality;
    s.num_sats = m.num_sats;
    return s;
}

DepthSample from_lcm(const depth_t &m) {
    DepthSample s;
    s.utime = m.utime;
    s.depth_m = m.depth_m;
    s.std_m = m.std_m;
    return s;
}

VehicleSample from_lcm(const vehicle_t &m) {
    VehicleSample s;
    s.utime = m.utime;
    s.event = static_cast<VehicleEvent>(m.event);
    s.mode = static_cast<VehicleMode>(m.mode);
    s.track_id = m.track_id;
    s.depth_m = m.depth_m;
    s.speed_mps = m.speed_mps;
    return s;
}

TrackCommand from_lcm(const track_t &m) {
    TrackCommand s;
    s.utime = m.utime;
    s.track_id = m.track_id;
    s.start_x_m = m.start_x_m;
    s.start_y_m = m.start_y_m;
    s.end_x_m = m.end_x_m;
    s.end_y_m = m.end_y_m;
    s.speed_mps = m.speed_mps;
    s.reason = m.reason;
    return s;
}

// ---- array-length pre-check ------------------------------------------------
// Offsets count from the start of the buffer (8-byte fingerprint included);
// LCM integers are big-endian.
namespace {

bool be32_at(const void *data, uint32_t size, size_t off, int32_t *v) {
    if (off + 4 > size)
        return false;
    const auto *p = static_cast<const uint8_t *>(data) + off;
    *v = static_cast<int32_t>((static_cast<uint32_t>(p[0]) << 24) |
                              (static_cast<uint32_t>(p[1]) << 16) |
                              (static_cast<uint32_t>(p[2]) << 8) | p[3]);
    return true;
}

// true when `count` elements of `elem` bytes fit in [off + 4, size). A negative
// count passes: decode() throws std::length_error for it, which decode_lcm catches.
bool fits(uint32_t size, size_t off, int32_t count, size_t elem) {
    if (count <= 0)
        return true;
    return off + 4 <= size && static_cast<uint64_t>(count) * elem <= size - off - 4;
}

} // namespace

bool lcm_arrays_fit(const nav_t *, const void *data, uint32_t size) {
    constexpr size_t kNState = 96; // hash 8, utime 8, x y heading 24, pos_cov 32, var 8, vel 16
    int32_t ns = 0, nc = 0;
    if (!be32_at(data, size, kNState, &ns))
        return true; // too short: decode refuses
    if (!fits(size, kNState, ns, 8))
        return false;
    const size_t kNCov = kNState + 4 + 8 * static_cast<size_t>(ns > 0 ? ns : 0);
    return !be32_at(data, size, kNCov, &nc) || fits(size, kNCov, nc, 8);
}

bool lcm_arrays_fit(const nav_trajectory_t *, const void *data, uint32_t size) {
    constexpr size_t kNSamples = 65;    // hash 8, four int64 32, boolean 1, three doubles 24
    constexpr size_t kSampleBytes = 72; // nav_sample_t: utime 8, 3 doubles 24, pos_cov 32, var 8
    int32_t n = 0;
    return !be32_at(data, size, kNSamples, &n) || fits(size, kNSamples, n, kSampleBytes);
}

bool lcm_arrays_fit(const coverage_tile_t *, const void *data, uint32_t size) {
    constexpr size_t kK = 73; // hash 8, 3 int64 24, 2 int32 8, boolean 1, 3 doubles 24, 2 int32 8
    int32_t k = 0, nb = 0;
    if (!be32_at(data, size, kK, &k))
        return true;
    if (!fits(size, kK, k, 8))
        return false;
    // levels, then tx, ty, n_values (int32 each) and encoding (int8)
    const size_t kNBytes = kK + 4 + 8 * static_cast<size_t>(k > 0 ? k : 0) + 13;
    return !be32_at(data, size, kNBytes, &nb) || fits(size, kNBytes, nb, 1);
}

bool lcm_arrays_fit(const coverage_status_t *, const void *data, uint32_t size) {
    // hash 8; 5 int64 40; 2 int64 16; 2 double 16; 2 boolean 2; 4 double 32;
    // 3 int64 24; 10 int64 80: last_error's length at 218
    constexpr size_t kLastError = 218;
    int32_t len = 0, nb = 0;
    if (!be32_at(data, size, kLastError, &len))
        return true; // too short: decode refuses
    if (len < 0 || static_cast<uint64_t>(len) > size)
        return true; // decode refuses the string
    // the string, then epoch 8, tiles_x 4, tiles_y 4, table_tiles 4, table_encoding 1
    const size_t kNTableBytes = kLastError + 4 + static_cast<size_t>(len) + 21;
    return !be32_at(data, size, kNTableBytes, &nb) || fits(size, kNTableBytes, nb, 1);
}

bool lcm_arrays_fit(const coverage_resync_t *, const void *data, uint32_t size) {
    constexpr size_t kNTiles = 37; // hash 8, 3 int64 24, boolean 1, int32 4
    int32_t n = 0;
    return !be32_at(data, size, kNTiles, &n) || fits(size, kNTiles, n, 4);
}

mission_t to_lcm(const MissionSample &s) {
    mission_t m;
    m.utime = s.utime;
    m.planner = s.planner;
    m.stop_rule = s.stop_rule;
    m.state = static_cast<int8_t>(s.state);
    m.tracks_done = s.tracks_done;
    m.track_id = s.track_id;
    m.offset_m = s.offset_m;
    m.benefit_bits = s.benefit_bits;
    m.predicted_area_mean = s.predicted_area_mean;
    m.mean_confidence = s.mean_confidence;
    m.frac16 = s.frac16;
    m.confident_mean = s.confident_mean;
    m.confidence = s.confidence;
    m.met16 = s.met16;
    m.met17 = s.met17;
    m.done = s.done;
    m.decision_ms = s.decision_ms;
    m.reason = s.reason;
    return m;
}

cov_pose_sample_t to_pose_sample(const nav_sample_t &p) {
    return {p.utime,       p.x_m,        p.y_m,
            p.heading_rad, p.pos_cov[0], 0.5 * (p.pos_cov[1] + p.pos_cov[2]),
            p.pos_cov[3]};
}

cov_pose_sample_t to_pose_sample(const nav_t &m) {
    return {m.utime,       m.x_m,        m.y_m,
            m.heading_rad, m.pos_cov[0], 0.5 * (m.pos_cov[1] + m.pos_cov[2]),
            m.pos_cov[3]};
}

TrajectoryWindow from_lcm(const nav_trajectory_t &m) {
    TrajectoryWindow w;
    w.utime = m.utime;
    w.window_id = m.window_id;
    w.window_start_utime = m.window_start_utime;
    w.window_end_utime = m.window_end_utime;
    w.samples.reserve(m.samples.size());
    for (const auto &p : m.samples)
        w.samples.push_back(to_pose_sample(p));
    return w;
}

CoverageStatusSample from_lcm(const coverage_status_t &m) {
    return {m.utime, m.last_window_id};
}

} // namespace cov
