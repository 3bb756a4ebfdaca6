// fuzz_lcm_handlers.cpp - libFuzzer target: every LCM message handler of the
// daemons' cores, decode + validate + core update, on arbitrary bytes.
//
// Input: a stream of records (fuzz_lcm_input.hpp): a selector byte picks the
// channel, then a length and an LCM-encoded payload. The cores live for the
// whole input, so sequences of mixed messages reach deep state:
//   NAV / SONAR / VEHICLE / NAV_TRAJECTORY -> cov::MapCore  (covmap)
//   COVERAGE_TILE                          -> cov::TileMirror (covplan's mirror)
//   DVL / HEADING / GPS / VEHICLE / DEPTH  -> cov::nav::NavCore (covnav)
// and, as in the live system, NavCore's NAV / NAV_TRAJECTORY outputs go on to
// the MapCore and the MapCore's tiles to a second mirror. Invariants checked
// (abort = a finding): tiles the MapCore publishes are never refused by a
// mirror, and a decoded message that fails to decode leaves no state change
// to check (decode errors are the expected refusal).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include <cov/coverage_resync_t.hpp>
#include <cov/coverage_status_t.hpp>
#include <cov/coverage_tile_t.hpp>
#include <cov/depth_t.hpp>
#include <cov/dvl_t.hpp>
#include <cov/gps_t.hpp>
#include <cov/heading_t.hpp>
#include <cov/nav_t.hpp>
#include <cov/nav_trajectory_t.hpp>
#include <cov/sonar_t.hpp>
#include <cov/vehicle_t.hpp>

#include "cov/wire/lcm_convert.hpp"
#include "cov/wire/mirror.hpp"
#include "cov/wire/nav_convert.hpp"
#include "covnav/nav_core.hpp"
#include "fuzz_lcm_input.hpp"
#include "map_core.hpp"

namespace {

// A small grid (200 m x 150 m at 1 m: 7 x 5 tiles) keeps each input cheap
// while legs still cross tile borders and leave the grid.
cov::MapConfig fuzz_map_config() {
    cov::MapConfig c;
    c.origin_x_m = 0;
    c.origin_y_m = 0;
    c.width_m = 200;
    c.height_m = 150;
    c.cell_m = 2.0; // 100 x 75 cells: MapCore::create (region mask) stays cheap per input
    c.workspace_xy_m = {20, 10, 180, 10, 180, 140, 20, 140};
    c.publish_period_s = 1.0;
    return c;
}

// The default window (8192 filter steps) is zero-filled at construction: ~20 ms
// per input under ASan, most of the harness's time. 256 steps keep the speed and
// reach the window-full path far more often.
cov::nav::NavParams fuzz_nav_params() {
    cov::nav::NavParams p;
    p.window_capacity = 256;
    return p;
}

struct Pipeline : cov::nav::NavSink {
    std::unique_ptr<cov::MapCore> map;
    cov::MapCollector out;     ///< the map core's outputs until drain()
    cov::TileMirror mirror;    ///< fed the fuzzed COVERAGE_TILE messages
    cov::TileMirror published; ///< fed what the MapCore publishes
    cov::nav::NavCore nav{fuzz_nav_params(), cov::GeoOrigin{}};

    void on_nav(const cov::nav::NavEstimate &e) override {
        map->on_nav(cov::nav::to_nav_msg(e), &out);
    }
    void on_trajectory(const cov::nav::Trajectory &t) override {
        map->on_trajectory(cov::nav::to_trajectory_msg(t), &out);
    }
    void drain() {
        const cov::MapCollector::Output o = out.take();
        for (const cov::coverage_tile_t &t : o.tiles)
            if (published.apply(t) == cov::TileMirror::Result::kInvalid)
                std::abort();
        // nothing is lost between the core and this mirror: after every status
        // it must equal the published map exactly (the repair protocol's invariant)
        if (o.has_status && !published.check_status(o.status))
            std::abort();
    }
};

template <typename Msg> bool decode(const uint8_t *p, size_t n, Msg *m) {
    // cov::decode_lcm screens array lengths before decode() allocates
    // (cov::lcm_arrays_fit; regress/lcm_handlers/nav-huge-array-length.bin).
    return cov::decode_lcm(p, static_cast<uint32_t>(n), m);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    Pipeline pl;
    try {
        pl.map = cov::MapCore::create(fuzz_map_config(), cov::CurveSet{});
    } catch (const cov::ConfigError &) {
        std::abort(); // the fixed config must be accepted
    }

    size_t pos = 0;
    int records = 0;
    while (pos < size && records < 4096) {
        const uint8_t ch = data[pos++] % covfuzz::kChannelCount;
        size_t n = 0;
        if (pos + 2 <= size) {
            n = static_cast<size_t>(data[pos]) | (static_cast<size_t>(data[pos + 1]) << 8);
            pos += 2;
        } else {
            pos = size;
        }
        if (n > size - pos)
            n = size - pos;
        const uint8_t *p = data + pos;
        pos += n;
        ++records;
        switch (ch) {
        case covfuzz::kMapNav: {
            cov::nav_t m;
            if (decode(p, n, &m))
                pl.map->on_nav(m, &pl.out);
            break;
        }
        case covfuzz::kMapSonar: {
            cov::sonar_t m;
            if (decode(p, n, &m))
                pl.map->on_sonar(m);
            break;
        }
        case covfuzz::kMapVehicle: {
            cov::vehicle_t m;
            if (decode(p, n, &m))
                pl.map->on_vehicle(m);
            break;
        }
        case covfuzz::kMapTrajectory: {
            cov::nav_trajectory_t m;
            if (decode(p, n, &m))
                pl.map->on_trajectory(m, &pl.out);
            break;
        }
        case covfuzz::kMirrorTile: {
            cov::coverage_tile_t m;
            if (decode(p, n, &m))
                pl.mirror.apply(m);
            break;
        }
        case covfuzz::kMirrorStatus: {
            cov::coverage_status_t m;
            if (decode(p, n, &m)) {
                pl.mirror.check_status(m);
                cov::coverage_resync_t r;
                (void)pl.mirror.repair_request(m.utime, &r);
            }
            break;
        }
        case covfuzz::kMapResync: {
            cov::coverage_resync_t m;
            if (decode(p, n, &m))
                pl.map->on_resync(m);
            break;
        }
        case covfuzz::kNavDvl: {
            cov::dvl_t m;
            if (decode(p, n, &m))
                pl.nav.add_dvl(cov::from_lcm(m), &pl);
            break;
        }
        case covfuzz::kNavHeading: {
            cov::heading_t m;
            if (decode(p, n, &m))
                pl.nav.add_heading(cov::from_lcm(m));
            break;
        }
        case covfuzz::kNavGps: {
            cov::gps_t m;
            if (decode(p, n, &m))
                pl.nav.add_gps(cov::from_lcm(m), &pl);
            break;
        }
        case covfuzz::kNavVehicle: {
            cov::vehicle_t m;
            if (decode(p, n, &m))
                pl.nav.add_vehicle(cov::from_lcm(m));
            break;
        }
        case covfuzz::kNavDepth: {
            cov::depth_t m;
            if (decode(p, n, &m))
                pl.nav.add_depth(cov::from_lcm(m));
            break;
        }
        default:
            break;
        }
        pl.drain();
    }
    pl.map->publish_now(&pl.out);
    pl.drain();
    (void)pl.map->criteria();
    // what the map core keeps incrementally (live, the undo journal, the
    // published copy, the per-tile criteria) must equal a recomputation from scratch
    std::string why;
    if (!pl.map->self_check(&why)) {
        std::fprintf(stderr, "fuzz_lcm_handlers: map core self-check failed: %s\n", why.c_str());
        std::abort();
    }
    return 0;
}
