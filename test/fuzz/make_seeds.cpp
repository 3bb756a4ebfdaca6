// make_seeds.cpp - regenerates the seed corpora of test/fuzz/corpus/ from the
// repository's own data (preset curves, a small map file, the config files,
// slices of test/data/*.lcmlog, encoded messages of each type). Built as
// fuzz_make_seeds in the fuzz build; not a fuzzer.
//
//   fuzz_make_seeds <source dir> <corpus dir>
//
// Deterministic: the same sources give the same files. Each file < 50 KB.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <sys/stat.h>
#include <vector>

#include <cov/coverage_tile_t.hpp>
#include <cov/vehicle_t.hpp>

#include "fuzz_lcm_input.hpp"
#include "lcmlog.hpp"
#include "libcov/cov.h"
#include "libcov/mapfile.h"
#include "map_core.hpp"

namespace {

std::string g_src, g_out;
constexpr size_t kMaxSeed = 48 * 1024;

void mkdirs(const std::string &d) {
    std::string cur;
    for (size_t i = 0; i <= d.size(); ++i) {
        if (i == d.size() || d[i] == '/') {
            if (!cur.empty())
                ::mkdir(cur.c_str(), 0755);
        }
        if (i < d.size())
            cur += d[i];
    }
}

void put(const std::string &target, const std::string &name, const void *p, size_t n) {
    if (n > kMaxSeed)
        n = kMaxSeed;
    const std::string dir = g_out + "/" + target;
    mkdirs(dir);
    std::ofstream f(dir + "/" + name, std::ios::binary);
    f.write(static_cast<const char *>(p), static_cast<std::streamsize>(n));
    if (!f) {
        std::fprintf(stderr, "cannot write %s/%s\n", dir.c_str(), name.c_str());
        std::exit(1);
    }
}
void put(const std::string &target, const std::string &name, const std::string &s) {
    put(target, name, s.data(), s.size());
}
void put(const std::string &target, const std::string &name, const std::vector<uint8_t> &v) {
    put(target, name, v.data(), v.size());
}

std::string slurp(const std::string &path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) {
        std::fprintf(stderr, "cannot read %s\n", path.c_str());
        std::exit(1);
    }
    return std::string(std::istreambuf_iterator<char>(f), {});
}

void curves() {
    for (const char *const *n = cov_curve_preset_names(); *n; ++n) {
        cov_curve_t *c = nullptr;
        if (cov_curve_preset(*n, &c) != COV_OK)
            std::exit(1);
        std::string csv = "lateral_range_m,confidence\n";
        char line[96];
        for (size_t i = 0; i < cov_curve_size(c); ++i) {
            double r, w;
            cov_curve_point(c, i, &r, &w);
            std::snprintf(line, sizeof line, "%.17g,%.17g\n", r, w);
            csv += line;
        }
        cov_curve_destroy(c);
        put("curve_csv", std::string(*n) + ".csv", csv);
    }
    put("curve_csv", "pdetect.csv",
        std::string("lateral_range_m,p_detect\n-20,0.5\n-5,0.9\n0,0.6\n5,0.9\n20,0.5\n"));
    put("curve_csv", "crlf_comment.csv",
        std::string("# a comment\r\nlateral_range_m,confidence\r\n0,1\r\n10,0.75\r\n25,0.5\r\n"));
}

void mapfiles() {
    cov_grid_config_t cfg{};
    cfg.origin_x_m = -10;
    cfg.origin_y_m = 5;
    cfg.cell_m = 0.5;
    cfg.width_cells = 70; // 3 x 2 tiles, partial ones at the edges
    cfg.height_cells = 40;
    const double w[] = {0.6, 0.75, 0.9, 1.0};
    if (cov_levels_make(4, w, &cfg.levels) != COV_OK)
        std::exit(1);
    for (int tiles = 0; tiles <= 1; ++tiles) {
        cov_grid_t *g = nullptr;
        if (cov_grid_create(&cfg, &g) != COV_OK)
            std::exit(1);
        if (tiles) {
            std::vector<cov_q16_t> t(static_cast<size_t>(COV_TILE_CELLS) * 4);
            for (size_t i = 0; i < t.size(); ++i)
                t[i] = static_cast<cov_q16_t>(COV_Q16_ONE - (i % 4) * 997 - (i / 4) % 300);
            if (cov_grid_tile_set(g, 2, 1, t.data()) != COV_OK)
                std::exit(1);
        }
        cov_mapfile_meta_t meta{1700000000000000LL, tiles ? 3 : -1, 44.6488, -63.5752};
        uint8_t *buf = nullptr;
        size_t n = 0;
        if (cov_mapfile_encode(g, &meta, &buf, &n) != COV_OK)
            std::exit(1);
        put("mapfile", tiles ? "one_tile.covmap" : "empty.covmap", buf, n);
        std::free(buf);
        cov_grid_destroy(g);
    }
}

void configs() {
    put("config", "libcov.toml", slurp(g_src + "/daemons/etc/libcov.toml"));
    put("config", "covreplay.toml", slurp(g_src + "/test/data/covreplay.toml"));
    put("config", "live-small.toml", slurp(g_src + "/scripts/live-small.toml"));
    put("config", "curves.toml",
        std::string("[origin]\nlat_deg = 10.5\nlon_deg = 20.25\n\n[map]\ncell_m = 1.0\n"
                    "[map.curves]\nrock = \"rock.csv\"\n\n[sim]\nseabed_curve = \"rock\"\n"));
}

struct LogMsgs {
    std::vector<std::pair<std::string, std::vector<uint8_t>>> msgs;
};

LogMsgs read_log(const std::string &path, size_t max_events) {
    LogMsgs out;
    cov::replay::LogReader r;
    std::string err;
    if (!r.open(path, &err)) {
        std::fprintf(stderr, "%s\n", err.c_str());
        std::exit(1);
    }
    cov::replay::LogEvent ev;
    while (out.msgs.size() < max_events && r.next(&ev))
        out.msgs.emplace_back(std::string(ev.channel),
                              std::vector<uint8_t>(ev.data, ev.data + ev.size));
    return out;
}

void logs_and_messages() {
    const char *names[] = {"lawnmower", "adaptive", "sand_confident"};
    for (const char *n : names) {
        const std::string log = slurp(g_src + "/test/data/" + n + ".lcmlog");
        // the head of each log (its last event usually cut: a truncated event)
        put("lcmlog", std::string(n) + "_head.lcmlog", log.substr(0, 40000));
    }
    {
        // damage: garbage between events, a bad magic, a cut event
        std::string s = slurp(g_src + "/test/data/lawnmower.lcmlog").substr(0, 6000);
        s.insert(700, "GARBAGE-GARBAGE");
        s[2000] ^= 0x5a;
        s.resize(5000);
        put("lcmlog", "damaged.lcmlog", s);
    }

    // lcm_handlers: the first messages of the lawnmower log as one stream;
    // every channel the handlers know, VEHICLE to both cores.
    const LogMsgs lm = read_log(g_src + "/test/data/lawnmower.lcmlog", 20000);
    std::map<int, std::vector<uint8_t>> per_channel;
    std::map<int, int> count;
    std::vector<uint8_t> stream;
    for (const auto &[ch, b] : lm.msgs) {
        const int c = covfuzz::channel_of(ch);
        if (c < 0)
            continue;
        if (stream.size() < 12000) {
            covfuzz::append_record(&stream, static_cast<uint8_t>(c), b.data(), b.size());
            if (c == covfuzz::kMapVehicle)
                covfuzz::append_record(&stream, covfuzz::kNavVehicle, b.data(), b.size());
        }
        if (count[c]++ < 4 && per_channel[c].size() < 20000) {
            covfuzz::append_record(&per_channel[c], static_cast<uint8_t>(c), b.data(), b.size());
            if (c == covfuzz::kMapVehicle)
                covfuzz::append_record(&per_channel[covfuzz::kNavVehicle], covfuzz::kNavVehicle,
                                       b.data(), b.size());
        }
    }
    put("lcm_handlers", "lawnmower_stream.bin", stream);
    for (const auto &[c, v] : per_channel)
        put("lcm_handlers", "channel_" + std::to_string(c) + ".bin", v);

    // COVERAGE_TILE is not in the logs: publish a few from a MapCore fed the
    // map-side messages of the stream.
    cov::MapConfig mc;
    mc.origin_x_m = 0;
    mc.origin_y_m = 0;
    mc.width_m = 200;
    mc.height_m = 150;
    mc.cell_m = 1.0;
    mc.workspace_xy_m = {20, 10, 180, 10, 180, 140, 20, 140};
    std::unique_ptr<cov::MapCore> core;
    try {
        core = cov::MapCore::create(mc, cov::CurveSet{});
    } catch (const cov::ConfigError &e) {
        std::fprintf(stderr, "MapCore: %s\n", e.what());
        std::exit(1);
    }
    cov::MapCollector out;
    std::vector<uint8_t> tiles;
    int ntiles = 0;
    for (const auto &[ch, b] : lm.msgs) {
        const uint32_t n = static_cast<uint32_t>(b.size());
        if (ch == "NAV") {
            cov::nav_t m;
            if (m.decode(b.data(), 0, static_cast<int>(n)) >= 0)
                core->on_nav(m, &out);
        } else if (ch == "SONAR") {
            cov::sonar_t m;
            if (m.decode(b.data(), 0, static_cast<int>(n)) >= 0)
                core->on_sonar(m);
        } else if (ch == "VEHICLE") {
            cov::vehicle_t m;
            if (m.decode(b.data(), 0, static_cast<int>(n)) >= 0)
                core->on_vehicle(m);
        }
        for (const cov::coverage_tile_t &t : out.take().tiles) {
            if (ntiles >= 6)
                break;
            std::vector<uint8_t> enc(static_cast<size_t>(t.getEncodedSize()));
            t.encode(enc.data(), 0, static_cast<int>(enc.size()));
            if (tiles.size() + enc.size() > 45000)
                break;
            covfuzz::append_record(&tiles, covfuzz::kMirrorTile, enc.data(), enc.size());
            ++ntiles;
        }
    }
    put("lcm_handlers", "coverage_tiles.bin", tiles);
}

} // namespace

int main(int argc, char **argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: %s <source dir> <corpus dir>\n", argv[0]);
        return 2;
    }
    g_src = argv[1];
    g_out = argv[2];
    curves();
    mapfiles();
    configs();
    logs_and_messages();
    std::printf("seeds written to %s\n", g_out.c_str());
    return 0;
}
