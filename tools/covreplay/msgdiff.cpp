// msgdiff.cpp - see msgdiff.hpp.
#include "msgdiff.hpp"

#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "cov/coverage_resync_t.hpp"
#include "cov/coverage_status_t.hpp"
#include "cov/coverage_tile_t.hpp"
#include "cov/dvl_t.hpp"
#include "cov/gps_t.hpp"
#include "cov/heading_t.hpp"
#include "cov/mission_t.hpp"
#include "cov/nav_sample_t.hpp"
#include "cov/nav_status_t.hpp"
#include "cov/nav_t.hpp"
#include "cov/nav_trajectory_t.hpp"
#include "cov/sim_status_t.hpp"
#include "cov/sonar_t.hpp"
#include "cov/track_t.hpp"
#include "cov/truth_t.hpp"
#include "cov/vehicle_t.hpp"
#include "cov/wire/lcm_convert.hpp"
#include "cov/wire/tile_codec.hpp"
#include "lcmlog.hpp"

namespace cov::replay {

const char *type_name_of(int64_t hash) {
#define COV_KNOWN(T)                                                                               \
    if (hash == T::getHash())                                                                      \
        return "cov." #T;
    COV_KNOWN(coverage_resync_t)
    COV_KNOWN(coverage_status_t)
    COV_KNOWN(coverage_tile_t)
    COV_KNOWN(depth_t)
    COV_KNOWN(dvl_t)
    COV_KNOWN(gps_t)
    COV_KNOWN(heading_t)
    COV_KNOWN(mission_t)
    COV_KNOWN(nav_sample_t)
    COV_KNOWN(nav_status_t)
    COV_KNOWN(nav_t)
    COV_KNOWN(nav_trajectory_t)
    COV_KNOWN(sim_status_t)
    COV_KNOWN(sonar_t)
    COV_KNOWN(track_t)
    COV_KNOWN(truth_t)
    COV_KNOWN(vehicle_t)
#undef COV_KNOWN
    return nullptr;
}

int64_t message_utime(const uint8_t *data, uint32_t size, int64_t fallback) {
    if (size < 16 || !type_name_of(fingerprint(data, size)))
        return fallback;
    return static_cast<int64_t>(be64(data + 8));
}

namespace {

std::string show(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}
std::string show(int64_t v) {
    return std::to_string(v);
}
std::string show(int32_t v) {
    return std::to_string(v);
}
std::string show(int8_t v) {
    return std::to_string(static_cast<int>(v));
}
std::string show(uint8_t v) {
    return std::to_string(static_cast<int>(v));
}
std::string show(const std::string &v) {
    return "\"" + v + "\"";
}

/** Collects the first difference. Doubles compare by bits (the replay must be
 *  byte-identical, so -0 != 0 and equal NaNs are equal). */
struct Differ {
    std::string first;
    bool done() const { return !first.empty(); }

    template <class T> void f(const std::string &name, const T &a, const T &b) {
        if (done())
            return;
        bool same;
        if constexpr (std::is_floating_point_v<T>)
            same = std::memcmp(&a, &b, sizeof a) == 0;
        else
            same = a == b;
        if (!same)
            first = name + ": replayed " + show(a) + " vs logged " + show(b);
    }
    template <class T>
    void v(const std::string &name, const std::vector<T> &a, const std::vector<T> &b) {
        if (done())
            return;
        if (a.size() != b.size()) {
            first = name + ": replayed " + std::to_string(a.size()) + " elements vs logged " +
                    std::to_string(b.size());
            return;
        }
        for (size_t i = 0; i < a.size() && !done(); i++)
            f(name + "[" + std::to_string(i) + "]", a[i], b[i]);
    }
    template <class T, size_t N>
    void arr(const std::string &name, const T (&a)[N], const T (&b)[N]) {
        for (size_t i = 0; i < N && !done(); i++)
            f(name + "[" + std::to_string(i) + "]", a[i], b[i]);
    }
};

#define F(x) d.f(#x, a.x, b.x)
#define V(x) d.v(#x, a.x, b.x)
#define A(x) d.arr(#x, a.x, b.x)

void cmp(Differ &d, const nav_t &a, const nav_t &b) {
    F(utime);
    F(x_m);
    F(y_m);
    F(heading_rad);
    A(pos_cov);
    F(heading_var_rad2);
    F(vel_east_mps);
    F(vel_north_mps);
    F(n_state);
    V(state);
    F(n_cov);
    V(cov);
    F(status);
    F(last_fix_utime);
    F(window_id);
}

void cmp(Differ &d, const nav_trajectory_t &a, const nav_trajectory_t &b) {
    F(utime);
    F(window_id);
    F(window_start_utime);
    F(window_end_utime);
    F(smoothed);
    F(fix_x_m);
    F(fix_y_m);
    F(fix_test_ratio);
    F(n_samples);
    if (d.done())
        return;
    if (a.samples.size() != b.samples.size()) {
        d.first = "samples: replayed " + std::to_string(a.samples.size()) + " vs logged " +
                  std::to_string(b.samples.size());
        return;
    }
    for (size_t i = 0; i < a.samples.size() && !d.done(); i++) {
        const nav_sample_t &x = a.samples[i], &y = b.samples[i];
        const std::string p = "samples[" + std::to_string(i) + "].";
        d.f(p + "utime", x.utime, y.utime);
        d.f(p + "x_m", x.x_m, y.x_m);
        d.f(p + "y_m", x.y_m, y.y_m);
        d.f(p + "heading_rad", x.heading_rad, y.heading_rad);
        d.arr(p + "pos_cov", x.pos_cov, y.pos_cov);
        d.f(p + "heading_var_rad2", x.heading_var_rad2, y.heading_var_rad2);
    }
}

void cmp(Differ &d, const coverage_tile_t &a, const coverage_tile_t &b) {
    F(utime);
    F(seq);
    F(publication);
    F(batch_size);
    F(batch_index);
    F(full);
    F(origin_x_m);
    F(origin_y_m);
    F(cell_m);
    F(width_cells);
    F(height_cells);
    F(k);
    V(levels);
    F(tx);
    F(ty);
    F(n_values);
    if (d.done())
        return;
    // the payload: compare the decoded histogram values, then the encoding
    std::vector<cov_q16_t> va, vb;
    std::string ea, eb;
    const bool oka = decode_tile_values(a, &va, &ea), okb = decode_tile_values(b, &vb, &eb);
    if (oka != okb) {
        d.first = std::string("data: ") + (oka ? "logged" : "replayed") +
                  " payload does not decode: " + (oka ? eb : ea);
        return;
    }
    if (oka) {
        const size_t k = a.k > 0 ? static_cast<size_t>(a.k) : 1;
        for (size_t i = 0; i < va.size() && i < vb.size(); i++)
            if (va[i] != vb[i]) {
                d.first = "data: value " + std::to_string(i) + " (cell " + std::to_string(i / k) +
                          " of tile, level " + std::to_string(i % k) + "): replayed " +
                          std::to_string(va[i]) + " vs logged " + std::to_string(vb[i]);
                return;
            }
    }
    F(encoding);
    F(n_bytes);
    V(data);
    F(epoch);
    F(version);
}

void cmp(Differ &d, const coverage_status_t &a, const coverage_status_t &b) {
    F(utime);
    F(publication);
    F(tile_seq_next);
    F(windows_folded);
    F(last_window_id);
    F(cells);
    F(cells_seen);
    F(mean_confidence);
    F(frac16);
    F(met16);
    F(met17);
    F(w_thresh);
    F(p2);
    F(p1);
    F(w_avg);
    F(tiles);
    F(memory_bytes);
    F(provisional_legs);
    F(nav_accepted);
    F(nav_rejected);
    F(trajectory_accepted);
    F(trajectory_rejected);
    F(sonar_accepted);
    F(sonar_rejected);
    F(vehicle_accepted);
    F(vehicle_rejected);
    F(checkpoints_written);
    F(checkpoint_failures);
    F(last_error);
    F(epoch);
    F(tiles_x);
    F(tiles_y);
    F(table_tiles);
    F(table_encoding);
    F(n_table_bytes);
    V(table);
}

void cmp(Differ &d, const coverage_resync_t &a, const coverage_resync_t &b) {
    F(utime);
    F(epoch);
    F(publication);
    F(full);
    F(tiles_x);
    F(n_tiles);
    V(tiles);
    F(requester);
}

void cmp(Differ &d, const mission_t &a, const mission_t &b) {
    F(utime);
    F(planner);
    F(stop_rule);
    F(state);
    F(tracks_done);
    F(track_id);
    F(offset_m);
    F(benefit_bits);
    F(predicted_area_mean);
    F(mean_confidence);
    F(frac16);
    F(confident_mean);
    F(confidence);
    F(met16);
    F(met17);
    F(done);
    F(reason);
    // decision_ms: wall-clock, not compared
}

void cmp(Differ &d, const track_t &a, const track_t &b) {
    F(utime);
    F(track_id);
    F(start_x_m);
    F(start_y_m);
    F(end_x_m);
    F(end_y_m);
    F(speed_mps);
    F(reason);
}
#undef F
#undef V
#undef A

template <class T>
bool try_type(int64_t h, const uint8_t *ra, uint32_t na, const uint8_t *lb, uint32_t nb,
              std::string *out) {
    if (h != T::getHash())
        return false;
    T a, b;
    const bool oka = decode_lcm(ra, na, &a), okb = decode_lcm(lb, nb, &b);
    if (!oka || !okb) {
        *out = std::string(!oka ? "replayed" : "logged") + " message does not decode as " +
               T::getTypeName();
        return true;
    }
    Differ d;
    cmp(d, a, b);
    *out = d.first;
    if (out->empty() && !std::is_same_v<T, mission_t>)
        *out = "encoded bytes differ (fields equal; trailing bytes?): replayed " +
               std::to_string(na) + " vs logged " + std::to_string(nb) + " bytes";
    return true;
}

} // namespace

std::string diff_messages(const uint8_t *ra, uint32_t na, const uint8_t *lb, uint32_t nb) {
    if (na == nb && (na == 0 || std::memcmp(ra, lb, na) == 0))
        return "";
    const int64_t ha = fingerprint(ra, na), hb = fingerprint(lb, nb);
    if (ha != hb || !type_name_of(ha)) {
        if (ha != hb) {
            char b[96];
            std::snprintf(b, sizeof b,
                          "fingerprint: replayed 0x%016" PRIx64 " vs logged 0x%016" PRIx64,
                          static_cast<uint64_t>(ha), static_cast<uint64_t>(hb));
            return b;
        }
        uint32_t i = 0;
        while (i < na && i < nb && ra[i] == lb[i])
            i++;
        if (i == na || i == nb)
            return "length: replayed " + std::to_string(na) + " vs logged " + std::to_string(nb) +
                   " bytes";
        return "byte " + std::to_string(i) + ": replayed " + std::to_string(ra[i]) + " vs logged " +
               std::to_string(lb[i]);
    }
    std::string out;
    if (try_type<nav_t>(ha, ra, na, lb, nb, &out) ||
        try_type<nav_trajectory_t>(ha, ra, na, lb, nb, &out) ||
        try_type<coverage_tile_t>(ha, ra, na, lb, nb, &out) ||
        try_type<coverage_status_t>(ha, ra, na, lb, nb, &out) ||
        try_type<coverage_resync_t>(ha, ra, na, lb, nb, &out) ||
        try_type<mission_t>(ha, ra, na, lb, nb, &out) ||
        try_type<track_t>(ha, ra, na, lb, nb, &out))
        return out;
    uint32_t i = 0;
    while (i < na && i < nb && ra[i] == lb[i])
        i++;
    if (i == na || i == nb)
        return "length: replayed " + std::to_string(na) + " vs logged " + std::to_string(nb) +
               " bytes";
    return "byte " + std::to_string(i) + ": replayed " + std::to_string(ra[i]) + " vs logged " +
           std::to_string(lb[i]);
}

} // namespace cov::replay
