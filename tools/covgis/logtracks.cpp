// logtracks.cpp - see logtracks.hpp.
#include "logtracks.hpp"

#include <cov/gps_t.hpp>
#include <cov/nav_t.hpp>
#include <cov/track_t.hpp>
#include <cov/truth_t.hpp>

#include <cmath>
#include <exception>
#include <map>
#include <stdexcept>

#include "cov/common/lcmlog.hpp"
#include "cov/wire/lcm_convert.hpp"

namespace cov::gis {

namespace {

// The generated decode behind cov::decode_lcm's array-length pre-check.
template <typename T> bool decode(const cov::replay::LogEvent &ev, T *m) {
    return cov::decode_lcm(ev.data, ev.size, m);
}

bool finite(double a, double b) {
    return std::isfinite(a) && std::isfinite(b);
}

} // namespace

Tracks read_log_tracks(const std::string &path, LogTracksCounters *counters) {
    cov::replay::LogReader rd;
    std::string err;
    if (!rd.open(path, &err))
        throw std::runtime_error(err);
    Tracks t;
    LogTracksCounters c;
    std::map<int64_t, size_t> leg_of_id;
    cov::replay::LogEvent ev;
    while (rd.next(&ev)) {
        c.events++;
        if (ev.channel == "TRACK") {
            cov::track_t m;
            if (!decode(ev, &m) || !finite(m.start_x_m, m.start_y_m) ||
                !finite(m.end_x_m, m.end_y_m) || !std::isfinite(m.speed_mps)) {
                c.skipped++;
                continue;
            }
            if (m.track_id < 0)
                continue;
            Leg l{m.track_id,
                  {m.start_x_m, m.start_y_m},
                  {m.end_x_m, m.end_y_m},
                  m.speed_mps,
                  m.reason,
                  m.utime};
            auto it = leg_of_id.find(m.track_id);
            if (it != leg_of_id.end()) {
                t.legs[it->second] = l;
            } else {
                leg_of_id[m.track_id] = t.legs.size();
                t.legs.push_back(l);
            }
        } else if (ev.channel == "NAV") {
            cov::nav_t m;
            if (!decode(ev, &m) || !finite(m.x_m, m.y_m)) {
                c.skipped++;
                continue;
            }
            if (m.status != cov::nav_t::STATUS_UNINITIALISED)
                t.estimated.push_back({m.x_m, m.y_m});
        } else if (ev.channel == "TRUTH") {
            cov::truth_t m;
            if (!decode(ev, &m) || !finite(m.x_m, m.y_m)) {
                c.skipped++;
                continue;
            }
            t.truth.push_back({m.x_m, m.y_m});
        } else if (ev.channel == "GPS") {
            cov::gps_t m;
            if (!decode(ev, &m) || !finite(m.lat_deg, m.lon_deg) || std::fabs(m.lat_deg) > 90.0 ||
                std::fabs(m.lon_deg) > 180.0) {
                c.skipped++;
                continue;
            }
            if (m.fix_quality > 0)
                t.gps.push_back({m.utime, m.lat_deg, m.lon_deg, m.h_std_m, (int)m.fix_quality});
        }
    }
    c.problems = (int64_t)rd.problem_count();
    if (counters)
        *counters = c;
    return t;
}

} // namespace cov::gis
