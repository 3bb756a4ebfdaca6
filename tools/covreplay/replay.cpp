// replay.cpp - see replay.hpp. The wiring follows tools/covmission/mission.cpp
// line by line (Mission::Impl); keep the two in step.
#include "replay.hpp"

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <sstream>

#include "cov/common/json_number.hpp"
#include "cov/mission_t.hpp"
#include "cov/nav_status_t.hpp"
#include "cov/wire/lcm_convert.hpp"
#include "cov/wire/mirror.hpp"
#include "cov/wire/nav_convert.hpp"
#include "libcov/mapfile.h"
#include "libcov/tile_zstd.h"
#include "msgdiff.hpp"

namespace cov::replay {

bool Channels::set(const std::string &role, const std::string &name) {
    std::string *f = nullptr;
    if (role == "DVL")
        f = &dvl;
    else if (role == "HEADING")
        f = &heading;
    else if (role == "GPS")
        f = &gps;
    else if (role == "VEHICLE")
        f = &vehicle;
    else if (role == "DEPTH")
        f = &depth;
    else if (role == "SONAR")
        f = &sonar;
    else if (role == "TRACK")
        f = &track;
    else if (role == "NAV")
        f = &nav;
    else if (role == "NAV_TRAJECTORY")
        f = &trajectory;
    else if (role == "COVERAGE_TILE")
        f = &tile;
    else if (role == "COVERAGE_STATUS")
        f = &status;
    else if (role == "MISSION")
        f = &mission;
    if (!f || name.empty() || name.size() > kMaxChannelLen)
        return false;
    *f = name;
    return true;
}

namespace {

/** Decode one event as T: the fingerprint must match and the message must
 *  use exactly the event's bytes. */
template <class T> bool decode_exact(const LogEvent &ev, T *m, std::string *why) {
    const int64_t h = fingerprint(ev.data, ev.size);
    if (ev.size < 8 || h != T::getHash()) {
        const char *other = type_name_of(h);
        char b[160];
        std::snprintf(b, sizeof b, "fingerprint 0x%016" PRIx64 " (%s) is not %s",
                      static_cast<uint64_t>(h), other ? other : "not one of ours",
                      T::getTypeName());
        *why = b;
        return false;
    }
    int n = -1;
    try {
        n = m->decode(ev.data, 0, static_cast<int>(ev.size));
    } catch (const std::exception &) {
        n = -1;
    }
    if (n < 0) {
        *why = std::string("does not decode as ") + T::getTypeName() + " (" +
               std::to_string(ev.size) + " bytes)";
        return false;
    }
    if (static_cast<uint32_t>(n) != ev.size) {
        *why = std::string("decodes as ") + T::getTypeName() + " in " + std::to_string(n) +
               " of its " + std::to_string(ev.size) + " bytes";
        return false;
    }
    return true;
}

enum class Role {
    kNone,
    kDvl,
    kHeading,
    kGps,
    kVehicle,
    kDepth,
    kSonar,
    kTrack,
    kNav,
    kTrajectory,
    kTile,
    kStatus,
    kMission
};

Role role_of(const Channels &c, std::string_view ch) {
    if (ch == c.dvl)
        return Role::kDvl;
    if (ch == c.heading)
        return Role::kHeading;
    if (ch == c.gps)
        return Role::kGps;
    if (ch == c.vehicle)
        return Role::kVehicle;
    if (ch == c.depth)
        return Role::kDepth;
    if (ch == c.sonar)
        return Role::kSonar;
    if (ch == c.track)
        return Role::kTrack;
    if (ch == c.nav)
        return Role::kNav;
    if (ch == c.trajectory)
        return Role::kTrajectory;
    if (ch == c.tile)
        return Role::kTile;
    if (ch == c.status)
        return Role::kStatus;
    if (ch == c.mission)
        return Role::kMission;
    return Role::kNone;
}

bool is_input(Role r) {
    return r == Role::kDvl || r == Role::kHeading || r == Role::kGps || r == Role::kVehicle ||
           r == Role::kDepth || r == Role::kSonar;
}

} // namespace

LogScan scan_log(LogReader &r, const Channels &ch) {
    LogScan s;
    r.rewind();
    LogEvent ev;
    while (r.next(&ev)) {
        s.events++;
        s.counts[std::string(ev.channel)]++;
        const Role role = role_of(ch, ev.channel);
        if (is_input(role))
            s.input_events++;
        const int64_t h = fingerprint(ev.data, ev.size);
        if (!s.have_start && ev.size >= 16 && type_name_of(h)) {
            s.have_start = true;
            s.start_utime = message_utime(ev.data, ev.size, 0);
        }
        std::string why;
        if (role == Role::kMission && s.planner.empty()) {
            mission_t m;
            if (decode_exact(ev, &m, &why)) {
                s.planner = m.planner;
                s.stop_rule = m.stop_rule;
            }
        }
        if (role == Role::kSonar && s.seabed.empty()) {
            sonar_t m;
            if (decode_exact(ev, &m, &why))
                s.seabed = m.curve;
        }
    }
    r.rewind();
    return s;
}

struct Replayer::Impl : public nav::NavSink {
    ReplayConfig cfg;
    std::unique_ptr<nav::NavCore> nav;
    std::unique_ptr<MapCore> est;
    MapCollector est_out; // est's outputs until flush_est() handles them
    std::unique_ptr<PlanCore> plan;
    TileMirror mirror;
    LogWriter *out = nullptr;
    ReplayResult *res = nullptr;
    int64_t last_path_utime = 0;
    std::vector<uint8_t> buf;

    std::unique_ptr<MissionSequencer> seq; // when to decide: covmission's and covplan's rule

    // --check: logged and replayed messages per derived channel, compared in order
    struct Rec {
        std::vector<uint8_t> bytes;
        int64_t utime = 0;
        uint64_t offset = 0;
        bool undecodable = false;
    };
    struct Queue {
        std::deque<Rec> logged, replayed;
        ChannelCheck *stats = nullptr;
        std::string name;
    };
    std::map<std::string, Queue> queues;

    // ---- output
    template <class M> void emit(const std::string &ch, const M &msg, int64_t utime) {
        const int n = msg.getEncodedSize();
        buf.resize(static_cast<size_t>(n));
        msg.encode(buf.data(), 0, n);
        if (out)
            out->write(ch, utime, buf.data(), static_cast<uint32_t>(n));
        res->outputs[ch]++;
        res->output_events++;
        auto q = queues.find(ch);
        if (q != queues.end() && q->second.stats->present) {
            Rec r;
            r.bytes = buf;
            r.utime = utime;
            q->second.replayed.push_back(std::move(r));
            q->second.stats->replayed++;
            compare(q->second);
        }
    }

    void logged(Queue &q, const LogEvent &ev, bool ok) {
        Rec r;
        r.bytes.assign(ev.data, ev.data + ev.size);
        r.utime = message_utime(ev.data, ev.size, ev.timestamp);
        r.offset = ev.offset;
        r.undecodable = !ok;
        q.logged.push_back(std::move(r));
        q.stats->logged++;
        compare(q);
    }

    void compare(Queue &q) {
        while (!q.logged.empty() && !q.replayed.empty()) {
            const Rec &l = q.logged.front();
            const Rec &r = q.replayed.front();
            const int64_t index = q.stats->compared + q.stats->not_compared;
            if (l.undecodable) {
                q.stats->not_compared++;
            } else {
                q.stats->compared++;
                const std::string d =
                    diff_messages(r.bytes.data(), static_cast<uint32_t>(r.bytes.size()),
                                  l.bytes.data(), static_cast<uint32_t>(l.bytes.size()));
                if (d.empty()) {
                    q.stats->identical++;
                } else {
                    q.stats->differing++;
                    res->identical = false;
                    if (!res->first_difference.any)
                        res->first_difference = {true, q.name, index, l.utime, l.offset, d};
                }
            }
            q.logged.pop_front();
            q.replayed.pop_front();
        }
    }

    void finish_checks() {
        for (auto &kv : queues) {
            Queue &q = kv.second;
            if (!q.stats->present)
                continue;
            if (q.logged.empty() && q.replayed.empty())
                continue;
            res->identical = false;
            if (!res->first_difference.any) {
                FirstDifference &f = res->first_difference;
                f.any = true;
                f.channel = q.name;
                f.index = q.stats->compared + q.stats->not_compared;
                const Rec &r = q.logged.empty() ? q.replayed.front() : q.logged.front();
                f.utime = r.utime;
                f.offset = r.offset;
                f.field = "count: replayed " + std::to_string(q.stats->replayed) + " vs logged " +
                          std::to_string(q.stats->logged) + " messages";
            }
        }
    }

    // ---- covmission's wiring (Mission::Impl), minus the simulator and the
    // evaluation maps
    void flush_est() {
        MapCollector::Output o = est_out.take();
        for (const auto &t : o.tiles) {
            emit(cfg.ch.tile, t, t.utime);
            mirror.apply(t);
        }
        if (!o.has_status)
            return;
        emit(cfg.ch.status, o.status, o.status.utime);
        if (mirror.check_status(o.status) && mirror.cold())
            plan->refresh(mirror.grid()); // the decision then reads few cold tiles
        seq->on_status(from_lcm(o.status));
        if (mirror.exact())
            step(false);
    }

    // As covmission's Mission::Impl::step; the repair is a full publication
    // (the replay's link loses nothing).
    void step(bool may_repair) {
        if (cfg.open_loop)
            return;
        SeqStep st = seq->next({mirror.exact(), mirror.missing_tiles()});
        if (st.action == SeqAction::kRequestTiles && may_repair) {
            est->request_resync();
            est->publish_now(&est_out);
            flush_est(); // decides if that made the mirror exact
            st = seq->next({mirror.exact(), mirror.missing_tiles()});
        }
        if (st.action == SeqAction::kDecide)
            decide(st);
    }

    void on_fix(const GpsSample &g, const nav::GpsResult &r) override {
        res->nav_report.add_fix(g, r);
    }

    void on_nav(const nav::NavEstimate &e) override {
        nav_t msg = nav::to_nav_msg(e);
        emit(cfg.ch.nav, msg, msg.utime);
        if (res->nav_path.empty() || dt_s(last_path_utime, msg.utime) >= 1.0) {
            res->nav_path.emplace_back(msg.x_m, msg.y_m);
            last_path_utime = msg.utime;
        }
        est->on_nav(msg, &est_out);
        flush_est();
    }

    void on_trajectory(const nav::Trajectory &t) override {
        nav_trajectory_t msg = nav::to_trajectory_msg(t);
        emit(cfg.ch.trajectory, msg, msg.utime);
        seq->on_trajectory(from_lcm(msg)); // before the fold: its status makes the decision due
        est->on_trajectory(msg, &est_out);
        flush_est();
        step(true);
    }

    void on_vehicle(const vehicle_t &v) {
        nav->add_vehicle(from_lcm(v));
        est->on_vehicle(v);
        flush_est();
        seq->on_vehicle(from_lcm(v)); // a refused one (time went backwards) arms nothing
        step(true);                   // the no-window timeout
    }

    void decide(const SeqStep &st) {
        const nav::NavEstimate e = nav->estimate();
        const double vx = nav->initialised() ? e.x[0] : cfg.start_x_m;
        const double vy = nav->initialised() ? e.x[1] : cfg.start_y_m;
        if (st.observe_window)
            plan->observe_trajectory(seq->window());
        PlanDecision d = plan->decide(mirror.grid() ? mirror.grid() : est->live(), vx, vy);
        res->decisions++;
        const SeqDecision sd = seq->decided(d, st.utime); // decision_ms 0, as covmission
        emit(cfg.ch.mission, to_lcm(sd.mission), st.utime);
        if (d.done) {
            res->mission_done = true;
            res->end_reason = d.reason;
            return;
        }
        emit(cfg.ch.track, to_lcm(sd.track), st.utime);
        res->tracks++;
    }

    // ---- the replay, event by event

    /// The derived channels (compared with the log's own), their check queues
    /// and the result's header.
    std::vector<std::string> setup_checks(const LogScan &scan) {
        const Channels &C = cfg.ch;
        res->open_loop = cfg.open_loop;
        res->planner = planner_name(cfg.plan.planner);
        res->stop_rule = stop_rule_name(cfg.plan.stop_rule);
        res->seabed = cfg.map.default_curve;
        std::vector<std::string> derived = {C.nav, C.trajectory, C.tile, C.status};
        if (!cfg.open_loop) {
            derived.push_back(C.mission);
            derived.push_back(C.track);
        }
        for (const auto &d : derived) {
            ChannelCheck &cc = res->checks[d];
            auto it = scan.counts.find(d);
            cc.present = it != scan.counts.end() && it->second > 0;
            Queue &q = queues[d];
            q.stats = &cc;
            q.name = d;
        }
        return derived;
    }

    /// covmission's start: a surfaced vehicle, a full first publication, the
    /// first decision. Returns the start utime.
    int64_t start(const LogScan &scan) {
        const int64_t t_start = scan.have_start ? scan.start_utime : 1;
        res->start_utime = t_start;
        est->on_vehicle(to_lcm(
            VehicleSample{t_start, VehicleEvent::kNone, VehicleMode::kSurfaced, -1, 0.0, 0.0}));
        est->publish_now(&est_out);
        flush_est();
        seq->on_start(t_start);
        step(true);
        return t_start;
    }

    template <class M, class F>
    static bool take(const LogEvent &ev, std::string *why, int64_t *utime, F &&use) {
        M m;
        if (!decode_exact(ev, &m, why))
            return false;
        use(m);
        *utime = m.utime;
        return true;
    }

    /// One input message to its core; false (and *why) if it does not decode.
    bool feed_input(const LogEvent &ev, Role role, int64_t *utime, std::string *why) {
        switch (role) {
        case Role::kDvl:
            return take<dvl_t>(ev, why, utime,
                               [&](const dvl_t &m) { nav->add_dvl(from_lcm(m), this); });
        case Role::kHeading:
            return take<heading_t>(ev, why, utime,
                                   [&](const heading_t &m) { nav->add_heading(from_lcm(m)); });
        case Role::kGps:
            return take<gps_t>(ev, why, utime,
                               [&](const gps_t &m) { nav->add_gps(from_lcm(m), this); });
        case Role::kDepth:
            return take<depth_t>(ev, why, utime,
                                 [&](const depth_t &m) { nav->add_depth(from_lcm(m)); });
        case Role::kVehicle:
            return take<vehicle_t>(ev, why, utime, [&](const vehicle_t &m) { on_vehicle(m); });
        case Role::kSonar:
            return take<sonar_t>(ev, why, utime, [&](const sonar_t &m) {
                est->on_sonar(m);
                flush_est();
            });
        case Role::kTrack: // open loop: the log's tracks
            return take<track_t>(ev, why, utime, [&](const track_t &m) {
                emit(cfg.ch.track, m, m.utime);
                res->tracks++;
            });
        default:
            return false;
        }
    }

    template <class M> static bool decodes(const LogEvent &ev, std::string *why) {
        M m;
        return decode_exact(ev, &m, why);
    }

    /// A logged derived message: does it decode (it is compared, not read)?
    static bool check_derived(const LogEvent &ev, Role role, std::string *why) {
        switch (role) {
        case Role::kNav:
            return decodes<nav_t>(ev, why);
        case Role::kTrajectory:
            return decodes<nav_trajectory_t>(ev, why);
        case Role::kTile:
            return decodes<coverage_tile_t>(ev, why);
        case Role::kStatus:
            return decodes<coverage_status_t>(ev, why);
        case Role::kTrack:
            return decodes<track_t>(ev, why);
        case Role::kMission:
            return decodes<mission_t>(ev, why);
        default:
            return false;
        }
    }

    void event(const LogEvent &ev, const std::vector<std::string> &derived,
               int64_t *last_input_utime) {
        const std::string ch(ev.channel);
        ChannelStats &cs = res->channels[ch];
        if (cs.events == 0) {
            cs.first_timestamp = ev.timestamp;
            const char *t = type_name_of(fingerprint(ev.data, ev.size));
            cs.type = t ? t : "";
        }
        cs.events++;
        cs.bytes += ev.size;
        cs.last_timestamp = ev.timestamp;
        const Role role = role_of(cfg.ch, ch);
        std::string why;
        if (is_input(role) || (role == Role::kTrack && cfg.open_loop)) {
            cs.role = "input";
            int64_t utime = 0;
            if (!feed_input(ev, role, &utime, &why))
                return decode_failed(ev, cs, why);
            res->input_events++;
            *last_input_utime = std::max(*last_input_utime, utime);
        } else if (std::find(derived.begin(), derived.end(), ch) != derived.end()) {
            cs.role = "derived";
            res->derived_logged_events++;
            const bool ok = check_derived(ev, role, &why);
            if (!ok)
                decode_failed(ev, cs, why);
            logged(queues[ch], ev, ok);
        } else if (type_name_of(fingerprint(ev.data, ev.size))) {
            cs.role = "ignored";
            res->ignored_events++;
        } else {
            cs.role = "unknown";
            res->unknown_events++;
        }
    }

    /// The result's totals after the last event.
    void finish(const LogReader &log, int64_t t_start, int64_t last_input_utime) {
        res->problems = log.problems();
        res->garbage_regions = static_cast<int64_t>(log.garbage_regions());
        res->garbage_bytes = static_cast<int64_t>(log.garbage_bytes());
        res->truncated = log.truncated();
        res->end_utime = last_input_utime;
        res->log_span_s = dt_s(t_start, last_input_utime);
        res->criteria = est->criteria();
        cov_criteria_confident_mean(est->live(), est->region(), 1.0 - cfg.plan.confidence,
                                    &res->confident_mean);
        cov_mapfile_checksum(est->live(), &res->map_crc);
        res->map_counters = est->counters();
        res->nav_counters = nav->counters();
        if (res->end_reason.empty())
            res->end_reason = seq->done() ? "done" : "end of log";
    }

    void decode_failed(const LogEvent &ev, ChannelStats &cs, const std::string &why) {
        cs.decode_failures++;
        res->decode_failure_count++;
        if (res->decode_failures.size() < ReplayResult::kMaxKept)
            res->decode_failures.push_back({ev.offset, std::string(ev.channel), why});
    }
};

Replayer::Replayer() : impl_(new Impl) {}
Replayer::~Replayer() = default;

std::unique_ptr<Replayer> Replayer::create(const ReplayConfig &cfg, std::string *err) {
    std::unique_ptr<Replayer> r(new Replayer);
    Impl &I = *r->impl_;
    I.cfg = cfg;
    try {
        I.nav.reset(new nav::NavCore(cfg.nav, cfg.origin));
    } catch (const std::exception &e) {
        *err = std::string("[nav] ") + e.what();
        return nullptr;
    }
    try {
        I.est = MapCore::create(cfg.map, cfg.curves);
        I.plan = PlanCore::create(cfg.plan);
        I.mirror.set_cold(cov_tile_codec_zstd(), static_cast<int64_t>(cfg.map.cold_after_s * 1e6),
                          cfg.map.cold_cache_tiles);
    } catch (const ConfigError &e) {
        *err = e.what();
        return nullptr;
    }
    try {
        I.seq.reset(new MissionSequencer(cfg.sequencer, cfg.plan));
    } catch (const std::exception &e) {
        *err = e.what();
        return nullptr;
    }
    return r;
}

const cov_grid_t *Replayer::map() const {
    return impl_->est ? impl_->est->live() : nullptr;
}

bool Replayer::run(LogReader &log, const LogScan &scan, LogWriter *out, ReplayResult *res,
                   std::string *err, const Progress &progress) {
    Impl &I = *impl_;
    const Channels &C = I.cfg.ch;
    if (scan.input_events == 0) {
        std::string seen;
        for (const auto &kv : scan.counts)
            seen += (seen.empty() ? "" : ", ") + kv.first;
        *err = "the log has none of the input channels (" + C.dvl + ", " + C.heading + ", " +
               C.gps + ", " + C.vehicle + ", " + C.sonar + "): nothing to replay (" +
               std::to_string(scan.events) + " events" + (seen.empty() ? "" : " on " + seen) + ")";
        return false;
    }
    const auto wall0 = std::chrono::steady_clock::now();
    I.out = out;
    I.res = res;
    res->input_bytes = log.size();
    const std::vector<std::string> derived = I.setup_checks(scan);
    const int64_t t_start = I.start(scan);
    int64_t last_input_utime = t_start;
    log.rewind();
    LogEvent ev;
    while (log.next(&ev)) {
        res->events++;
        if (progress && (res->events & 0xfff) == 0)
            progress(ev.offset, log.size());
        I.event(ev, derived, &last_input_utime);
    }
    // covmission's end: one more publication
    I.est->publish_now(&I.est_out);
    I.flush_est();
    I.finish_checks();
    if (progress)
        progress(log.size(), log.size());
    I.finish(log, t_start, last_input_utime);
    res->wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    res->realtime_factor = res->wall_time_s > 0 ? res->log_span_s / res->wall_time_s : 0;
    return true;
}

bool save_map(const std::string &path, const cov_grid_t *g, const GeoOrigin &origin,
              std::string *err) {
    cov_mapfile_meta_t meta{0, -1, origin.lat_deg, origin.lon_deg};
    char e[256] = {0};
    if (cov_mapfile_save(path.c_str(), g, &meta, e, sizeof e) != COV_OK) {
        *err = e;
        return false;
    }
    return true;
}

// ---- summary.json and the golden text

namespace {
std::string jstr(const std::string &s) {
    std::string o = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') {
            o += '\\';
            o += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            char b[8];
            std::snprintf(b, sizeof b, "\\u%04x", c);
            o += b;
        } else {
            o += c;
        }
    }
    return o + "\"";
}
std::string hex32(uint32_t v) {
    char b[16];
    std::snprintf(b, sizeof b, "%08x", v);
    return b;
}
const char *jb(bool b) {
    return b ? "true" : "false";
}
} // namespace

std::string summary_json(const ReplayResult &r) {
    std::ostringstream o;
    o << "{\n  \"input\": " << jstr(r.input) << ",\n  \"input_bytes\": " << r.input_bytes
      << ",\n  \"events_read\": " << r.events << ",\n  \"channels\": {\n";
    size_t i = 0;
    for (const auto &kv : r.channels) {
        const ChannelStats &c = kv.second;
        o << "    " << jstr(kv.first) << ": {\"role\": " << jstr(c.role)
          << ", \"type\": " << jstr(c.type) << ", \"events\": " << c.events
          << ", \"bytes\": " << c.bytes << ", \"decode_failures\": " << c.decode_failures << "}"
          << (++i < r.channels.size() ? "," : "") << "\n";
    }
    o << "  },\n  \"input_events\": " << r.input_events
      << ",\n  \"logged_derived_events\": " << r.derived_logged_events
      << ",\n  \"ignored_events\": " << r.ignored_events
      << ",\n  \"unknown_events\": " << r.unknown_events
      << ",\n  \"corrupt\": {\"garbage_regions\": " << r.garbage_regions
      << ", \"garbage_bytes\": " << r.garbage_bytes
      << ", \"truncated_last_event\": " << jb(r.truncated)
      << ", \"decode_failures\": " << r.decode_failure_count << "},\n"
      << "  \"problems\": [\n";
    for (size_t k = 0; k < r.problems.size(); k++) {
        const LogProblem &p = r.problems[k];
        o << "    {\"kind\": "
          << jstr(p.kind == LogProblem::Kind::kGarbage ? "garbage" : "truncated")
          << ", \"offset\": " << p.offset << ", \"bytes\": " << p.bytes
          << ", \"channel\": " << jstr(p.channel) << ", \"what\": " << jstr(p.what) << "}"
          << (k + 1 < r.problems.size() ? "," : "") << "\n";
    }
    o << "  ],\n  \"decode_failures\": [\n";
    for (size_t k = 0; k < r.decode_failures.size(); k++) {
        const DecodeFailure &d = r.decode_failures[k];
        o << "    {\"offset\": " << d.offset << ", \"channel\": " << jstr(d.channel)
          << ", \"why\": " << jstr(d.why) << "}" << (k + 1 < r.decode_failures.size() ? "," : "")
          << "\n";
    }
    o << "  ],\n  \"outputs\": {";
    i = 0;
    for (const auto &kv : r.outputs)
        o << (i++ ? ", " : "") << jstr(kv.first) << ": " << kv.second;
    o << "},\n  \"output_events\": " << r.output_events << ",\n  \"start_utime\": " << r.start_utime
      << ",\n  \"end_utime\": " << r.end_utime
      << ",\n  \"log_span_s\": " << json_number(r.log_span_s)
      << ",\n  \"wall_time_s\": " << json_number(r.wall_time_s)
      << ",\n  \"realtime_factor\": " << json_number(r.realtime_factor)
      << ",\n  \"planner\": {\"mode\": " << jstr(r.open_loop ? "open-loop" : "closed-loop")
      << ", \"planner\": " << jstr(r.planner) << ", \"stop_rule\": " << jstr(r.stop_rule)
      << ", \"seabed\": " << jstr(r.seabed) << ", \"decisions\": " << r.decisions
      << ", \"tracks\": " << r.tracks << ", \"done\": " << jb(r.mission_done)
      << ", \"end_reason\": " << jstr(r.end_reason) << "},\n"
      << "  \"criteria\": {\"cells\": " << r.criteria.cells
      << ", \"cells_seen\": " << r.criteria.cells_seen
      << ", \"mean_confidence_17\": " << json_number(r.criteria.mean)
      << ", \"frac16\": " << json_number(r.criteria.frac16)
      << ", \"met16\": " << jb(r.criteria.met16) << ", \"met17\": " << jb(r.criteria.met17)
      << ", \"confident_mean\": " << json_number(r.confident_mean) << "},\n"
      << "  \"map_crc32\": " << jstr(hex32(r.map_crc)) << ",\n"
      << "  \"map_counters\": {\"nav_accepted\": " << r.map_counters.nav_accepted
      << ", \"nav_rejected\": " << r.map_counters.nav_rejected
      << ", \"trajectory_accepted\": " << r.map_counters.trajectory_accepted
      << ", \"trajectory_rejected\": " << r.map_counters.trajectory_rejected
      << ", \"trajectory_void\": " << r.map_counters.trajectory_void
      << ", \"sonar_accepted\": " << r.map_counters.sonar_accepted
      << ", \"sonar_rejected\": " << r.map_counters.sonar_rejected
      << ", \"vehicle_accepted\": " << r.map_counters.vehicle_accepted
      << ", \"vehicle_rejected\": " << r.map_counters.vehicle_rejected << "},\n"
      << "  \"nav_counters\": {\"dvl_accepted\": " << r.nav_counters.dvl_accepted
      << ", \"dvl_rejected\": " << r.nav_counters.dvl_rejected
      << ", \"heading_accepted\": " << r.nav_counters.heading_accepted
      << ", \"heading_rejected\": " << r.nav_counters.heading_rejected
      << ", \"gps_accepted\": " << r.nav_counters.gps_accepted
      << ", \"gps_rejected\": " << r.nav_counters.gps_rejected
      << ", \"gps_invalid\": " << r.nav_counters.gps_invalid
      << ", \"windows_published\": " << r.nav_counters.windows_published << "},\n"
      << "  \"nav\": " << nav::totals_json(r.nav_report.totals()) << ",\n"
      << "  \"check\": {\n    \"identical\": " << jb(r.identical) << ",\n    \"channels\": {\n";
    i = 0;
    for (const auto &kv : r.checks) {
        const ChannelCheck &c = kv.second;
        o << "      " << jstr(kv.first) << ": {\"present\": " << jb(c.present)
          << ", \"replayed\": " << c.replayed << ", \"logged\": " << c.logged
          << ", \"compared\": " << c.compared << ", \"identical\": " << c.identical
          << ", \"differing\": " << c.differing << ", \"not_compared\": " << c.not_compared << "}"
          << (++i < r.checks.size() ? "," : "") << "\n";
    }
    o << "    }";
    if (r.first_difference.any) {
        const FirstDifference &f = r.first_difference;
        o << ",\n    \"first_difference\": {\"channel\": " << jstr(f.channel)
          << ", \"index\": " << f.index << ", \"utime\": " << f.utime
          << ", \"offset\": " << f.offset << ", \"field\": " << jstr(f.field) << "}";
    }
    o << "\n  }\n}\n";
    return o.str();
}

std::string golden_text(const ReplayResult &r) {
    std::ostringstream o;
    auto kv = [&](const std::string &k, const std::string &v) { o << k << " " << v << "\n"; };
    kv("events_read", std::to_string(r.events));
    for (const auto &c : r.channels)
        kv("channel." + c.first, std::to_string(c.second.events) + " " + c.second.role + " " +
                                     (c.second.type.empty() ? "-" : c.second.type));
    kv("input_events", std::to_string(r.input_events));
    kv("unknown_events", std::to_string(r.unknown_events));
    kv("garbage_regions", std::to_string(r.garbage_regions));
    kv("garbage_bytes", std::to_string(r.garbage_bytes));
    kv("truncated_last_event", r.truncated ? "true" : "false");
    kv("decode_failures", std::to_string(r.decode_failure_count));
    for (const auto &c : r.outputs)
        kv("output." + c.first, std::to_string(c.second));
    kv("start_utime", std::to_string(r.start_utime));
    kv("end_utime", std::to_string(r.end_utime));
    kv("planner", r.planner + " " + r.stop_rule + " " + r.seabed +
                      (r.open_loop ? " open-loop" : " closed-loop"));
    kv("decisions", std::to_string(r.decisions));
    kv("tracks", std::to_string(r.tracks));
    kv("mission_done", r.mission_done ? "true" : "false");
    kv("criteria.cells", std::to_string(r.criteria.cells));
    kv("criteria.cells_seen", std::to_string(r.criteria.cells_seen));
    kv("criteria.mean_confidence_17", json_number(r.criteria.mean));
    kv("criteria.frac16", json_number(r.criteria.frac16));
    kv("criteria.met16", r.criteria.met16 ? "true" : "false");
    kv("criteria.met17", r.criteria.met17 ? "true" : "false");
    kv("confident_mean", json_number(r.confident_mean));
    kv("map_crc32", hex32(r.map_crc));
    kv("check.identical", r.identical ? "true" : "false");
    return o.str();
}

} // namespace cov::replay
