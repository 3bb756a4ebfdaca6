// mission.cpp - see mission.hpp.
#include "mission.hpp"

#include <lcm/eventlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <random>
#include <stdexcept>

#include "cov/common/lcm_handles.hpp"
#include "cov/coverage_resync_t.hpp"
#include "cov/mission_t.hpp"
#include "cov/wire/lcm_convert.hpp"
#include "cov/wire/mirror.hpp"
#include "cov/wire/nav_convert.hpp"
#include "libcov/tile_zstd.h"
#include "path_report.hpp"

namespace cov {
namespace {

constexpr int kRepairRounds = 8;           ///< request / answer rounds after a status
constexpr int kDecisionRepairRounds = 64;  ///< before a decision
constexpr double kTruthKeepS = 4 * 3600.0; ///< truth kept for the windows' NEES, s

/// Throw naming the call and the map when a libcov call fails.
void check(cov_status_t st, const char *what, const char *map) {
    if (st != COV_OK)
        throw std::runtime_error(std::string(what) + " on the " + map +
                                 " map: " + cov_status_str(st));
}

uint64_t splitmix64(uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

} // namespace

struct Mission::Impl : public sim::SimSink, public nav::NavSink {
    Mission &m;
    MissionConfig cfg;
    std::unique_ptr<sim::Sim> sim;
    std::unique_ptr<nav::NavCore> nav;
    std::unique_ptr<MapCore> est, bel, act;
    MapCollector est_out; // est's outputs until flush_est()/repair() handle them
    std::unique_ptr<PlanCore> plan;
    std::chrono::steady_clock::time_point wall0 = std::chrono::steady_clock::now();
    TileMirror mirror;
    EventLogPtr log;
    int64_t eventnum = 0;
    std::vector<uint8_t> buf;

    bool sonar_on = false;
    MissionSequencer seq; // when to decide: the rule covplan and covreplay follow
    MissionResult res;
    std::vector<double> decision_ms;
    bool have_truth = false;
    double last_tx = 0, last_ty = 0;
    int64_t last_path_utime = 0, last_nav_path_utime = 0;
    bool on_track = false;
    nav::NavReport report; // every fix, and the windows' NEES
    struct TruthPos {
        int64_t utime;
        double x_m, y_m;
    };
    std::deque<TruthPos> truth_hist; // for the windows' NEES (evaluation only)

    // message loss: one generator per link, seeded from the mission seed, drawn
    // only when that link is lossy (a loss-free mission draws nothing)
    std::mt19937_64 nav_rng, link_rng;
    bool deferred = false; // a due decision waits for an exact mirror (counted once)
    bool running = false;

    Impl(Mission &mm, const MissionConfig &c)
        : m(mm), cfg(c), seq(c.sequencer, c.plan),
          nav_rng(splitmix64(c.sim.seed ^ 0x4e41562d4c4f5353ull)),
          link_rng(splitmix64(c.sim.seed ^ 0x54494c452d4c4e4bull)) {}

    static bool lose(std::mt19937_64 &rng, double fraction) {
        if (!(fraction > 0))
            return false;
        return static_cast<double>(rng() >> 11) * 0x1.0p-53 < fraction;
    }

    template <class M> void write(const char *ch, const M &msg, int64_t utime) {
        if (!log || (!cfg.log_channels.empty() &&
                     std::find(cfg.log_channels.begin(), cfg.log_channels.end(), ch) ==
                         cfg.log_channels.end()))
            return;
        const int n = msg.getEncodedSize();
        buf.resize(static_cast<size_t>(n));
        msg.encode(buf.data(), 0, n);
        lcm_eventlog_event_t ev;
        std::memset(&ev, 0, sizeof ev);
        ev.eventnum = eventnum++;
        ev.timestamp = utime;
        ev.channellen = static_cast<int32_t>(std::strlen(ch));
        ev.datalen = n;
        ev.channel = const_cast<char *>(ch);
        ev.data = buf.data();
        if (lcm_eventlog_write_event(log.get(), &ev) != 0)
            throw std::runtime_error("cannot write the LCM log");
        res.log_events++;
    }

    // The map core's publication to the planner's mirror over the lossy link.
    void deliver(const MapCollector::Output &out) {
        MissionLoss &L = res.loss;
        for (const auto &t : out.tiles) {
            write("COVERAGE_TILE", t, t.utime);
            L.tiles_sent++;
            if (lose(link_rng, cfg.drop_tiles)) {
                L.tiles_dropped++;
                continue;
            }
            mirror.apply(t);
        }
        if (out.has_status) {
            write("COVERAGE_STATUS", out.status, out.status.utime);
            L.statuses++;
            L.max_table_bytes = std::max<int64_t>(L.max_table_bytes, out.status.n_table_bytes);
            if (mirror.check_status(out.status) && mirror.cold())
                plan->refresh(mirror.grid()); // the decision then reads few cold tiles
        }
    }

    // Per-tile repair: the mirror asks for what the latest table says it lacks,
    // the map core answers at once (both ways lossy). Returns mirror.exact().
    bool repair(int64_t utime, int rounds) {
        MissionLoss &L = res.loss;
        for (int r = 0; r < rounds && !mirror.exact(); r++) {
            coverage_resync_t req;
            if (!mirror.repair_request(utime, &req, "covmission"))
                break;
            write("COVERAGE_RESYNC", req, utime);
            L.repair_requests++;
            if (req.full)
                L.full_requests++;
            if (lose(link_rng, cfg.drop_tiles)) {
                L.requests_dropped++;
                continue;
            }
            const int queued = est->on_resync(req);
            if (queued > 0)
                L.tiles_requested += queued;
            est->publish_now(&est_out);
            L.repair_publications++;
            deliver(est_out.take());
        }
        return mirror.exact();
    }

    // Each publication's status (not the repair answers') is what the
    // sequencer sees; a due decision is taken on the mirror once it is exact.
    void flush_est() {
        MapCollector::Output out = est_out.take();
        deliver(out);
        if (!out.has_status)
            return;
        seq.on_status(from_lcm(out.status));
        if (!repair(out.status.utime, kRepairRounds))
            res.loss.inexact_after_status++;
        if (running && mirror.exact())
            step(false);
    }

    // Ask the sequencer; may_repair: on kRequestTiles, repair before deciding
    // (else the decision waits for the next status that makes the mirror exact).
    void step(bool may_repair) {
        SeqStep st = seq.next({mirror.exact(), mirror.missing_tiles()});
        if (st.action == SeqAction::kRequestTiles) {
            if (!may_repair)
                return;
            if (!repair(st.utime, kDecisionRepairRounds)) {
                res.loss.decisions_deferred += !deferred;
                deferred = true;
                return;
            }
            st = seq.next({mirror.exact(), mirror.missing_tiles()});
        }
        if (st.action == SeqAction::kDecide) {
            deferred = false;
            decide(st);
        }
    }

    void set_sonar(bool on, int64_t utime) {
        if (on == sonar_on)
            return;
        sonar_on = on;
        sonar_t s;
        s.utime = utime;
        s.on = on;
        s.range_m = 50.0;
        s.curve = cfg.map.default_curve;
        write("SONAR", s, utime);
        est->on_sonar(s);
        bel->on_sonar(s);
        act->on_sonar(s);
        flush_est();
    }

    // ---- simulator outputs
    void on_heading(const HeadingSample &s) override {
        write("HEADING", to_lcm(s), s.utime);
        nav->add_heading(s);
    }
    void on_dvl(const DvlSample &s) override {
        write("DVL", to_lcm(s), s.utime);
        nav->add_dvl(s, this);
    }
    void on_gps(const GpsSample &s, bool) override {
        write("GPS", to_lcm(s), s.utime);
        nav->add_gps(s, this);
    }
    void on_depth(const DepthSample &s) override {
        write("DEPTH", to_lcm(s), s.utime);
        nav->add_depth(s);
    }
    void on_vehicle(const VehicleSample &s) override {
        vehicle_t v = to_lcm(s);
        write("VEHICLE", v, s.utime);
        nav->add_vehicle(s);
        const bool was_on = on_track;
        on_track = s.mode == VehicleMode::kOnTrack;
        if (!on_track)
            set_sonar(false, s.utime);
        est->on_vehicle(v);
        bel->on_vehicle(v);
        act->on_vehicle(v);
        flush_est();
        if (on_track && !was_on)
            set_sonar(true, s.utime);
        if (running) {
            seq.on_vehicle(s); // the simulator's VEHICLE: never refused
            step(true);        // the no-window timeout
        }
    }
    void on_truth(const TruthSample &s) override {
        write("TRUTH", to_lcm(s), s.utime);
        truth_hist.push_back({s.utime, s.x_m, s.y_m});
        while (truth_hist.size() > 2 && dt_s(truth_hist.front().utime, s.utime) > kTruthKeepS)
            truth_hist.pop_front();
        if (have_truth) {
            const double step_m = std::hypot(s.x_m - last_tx, s.y_m - last_ty);
            res.path_length_m += step_m;
            if (on_track)
                res.survey_m += step_m;
        }
        have_truth = true;
        last_tx = s.x_m;
        last_ty = s.y_m;
        if (on_track && std::fabs(s.cross_track_m) > res.max_track_deviation_m)
            res.max_track_deviation_m = std::fabs(s.cross_track_m);
        if (s.utime - last_path_utime >= 1000000) {
            m.true_path_.emplace_back(s.x_m, s.y_m);
            last_path_utime = s.utime;
        }
        nav_t t{};
        t.utime = s.utime;
        t.x_m = s.x_m;
        t.y_m = s.y_m;
        t.heading_rad = s.heading_rad;
        t.window_id = 0;
        act->on_nav(t, nullptr);
    }

    // ---- navigation outputs
    void on_nav(const nav::NavEstimate &e) override {
        nav_t msg = nav::to_nav_msg(e);
        write("NAV", msg, msg.utime);
        res.loss.nav_sent++;
        if (lose(nav_rng, cfg.drop_nav)) {
            res.loss.nav_dropped++; // lost on its way to the estimated map
        } else {
            est->on_nav(msg, &est_out);
            flush_est();
        }
        nav_t b = msg;
        b.pos_cov[0] = b.pos_cov[1] = b.pos_cov[2] = b.pos_cov[3] = 0.0;
        b.window_id = 0;
        bel->on_nav(b, nullptr);
        if (e.status != nav::NavStatus::kUninitialised) {
            const TruthSample tr = sim->truth();
            const double err = std::hypot(msg.x_m - tr.x_m, msg.y_m - tr.y_m);
            if (err > res.max_nav_error_m)
                res.max_nav_error_m = err;
            if (msg.utime - last_nav_path_utime >= 1000000) {
                m.nav_path_.emplace_back(msg.x_m, msg.y_m);
                last_nav_path_utime = msg.utime;
            }
        }
    }
    void on_fix(const GpsSample &g, const nav::GpsResult &r) override { report.add_fix(g, r); }

    // The truth at `utime`, linearly interpolated; false outside the history.
    // *from: an index into the history where the search may start (every
    // entry before it is earlier than utime, else it starts over), set to the
    // entry found: a window's samples, in increasing time, walk the history
    // once instead of searching it per sample.
    bool truth_at(int64_t utime, double *x, double *y, size_t *from) const {
        size_t k = *from;
        if (k > truth_hist.size() || (k > 0 && truth_hist[k - 1].utime >= utime))
            k = 0;
        for (int steps = 0; k < truth_hist.size() && truth_hist[k].utime < utime; ++k)
            if (++steps == 16) { // far ahead: search the rest
                k = static_cast<size_t>(
                    std::lower_bound(truth_hist.begin() + static_cast<std::ptrdiff_t>(k),
                                     truth_hist.end(), utime,
                                     [](const TruthPos &p, int64_t u) { return p.utime < u; }) -
                    truth_hist.begin());
                break;
            }
        *from = k;
        if (k == truth_hist.size() || (k == 0 && truth_hist[0].utime != utime))
            return false;
        const TruthPos &b = truth_hist[k];
        if (b.utime == utime) {
            *x = b.x_m;
            *y = b.y_m;
            return true;
        }
        const TruthPos &a = truth_hist[k - 1];
        const double f = dt_s(a.utime, utime) / dt_s(a.utime, b.utime);
        *x = a.x_m + f * (b.x_m - a.x_m);
        *y = a.y_m + f * (b.y_m - a.y_m);
        return true;
    }

    void window_nees(const nav::Trajectory &t) {
        if (t.n_samples == 0) { // void: an earlier publication of it is no longer in the map
            report.drop_window(t.window_id);
            return;
        }
        nav::WindowNees w;
        w.window_id = t.window_id;
        w.start_utime = t.window_start_utime;
        w.end_utime = t.window_end_utime;
        const int64_t mid_utime =
            t.window_start_utime + (t.window_end_utime - t.window_start_utime) / 2;
        int64_t best = -1;
        double sum = 0.0;
        size_t from = 0;
        for (int i = 0; i < t.n_samples; i++) {
            const nav::PoseSample &p = t.samples[i];
            double tx = 0, ty = 0;
            if (!truth_at(p.utime, &tx, &ty, &from))
                continue;
            const double ex = p.x_m - tx, ey = p.y_m - ty;
            const double a = p.pos_cov[0], b = 0.5 * (p.pos_cov[1] + p.pos_cov[2]),
                         d = p.pos_cov[3];
            const double det = a * d - b * b;
            if (!(det > 0.0))
                continue;
            const double nees = (d * ex * ex - 2.0 * b * ex * ey + a * ey * ey) / det;
            sum += nees;
            w.samples++;
            const int64_t dist = std::llabs(p.utime - mid_utime);
            if (best < 0 || dist < best) {
                best = dist;
                w.mid = nees;
            }
        }
        if (w.samples == 0)
            return;
        w.mean = sum / w.samples;
        report.set_window(w);
    }

    void on_trajectory(const nav::Trajectory &t) override {
        window_nees(t);
        nav_trajectory_t msg = nav::to_trajectory_msg(t);
        write("NAV_TRAJECTORY", msg, msg.utime);
        seq.on_trajectory(from_lcm(msg)); // before the fold: its status makes the decision due
        est->on_trajectory(msg, &est_out);
        flush_est();
        step(true);
    }

    void decide(const SeqStep &st) {
        res.loss.decisions++;
        res.loss.decisions_on_exact_mirror += mirror.exact();
        res.loss.decisions_mirror_equal_map += cov_grid_equal(mirror.grid(), est->live()) == 1;
        const nav::NavEstimate e = nav->estimate();
        const double vx = nav->initialised() ? e.x[0] : cfg.sim.start_x_m;
        const double vy = nav->initialised() ? e.x[1] : cfg.sim.start_y_m;
        const auto t0 = std::chrono::steady_clock::now();
        if (st.observe_window)
            plan->observe_trajectory(seq.window());
        PlanDecision d = plan->decide(mirror.grid() ? mirror.grid() : est->live(), vx, vy);
        decision_ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
        if (m.keep_snapshots_ && st.observe_window) {
            cov_grid_t *g = nullptr;
            if (cov_grid_clone(est->live(), &g) == COV_OK)
                m.snapshots_.push_back({GridPtr(g), m.true_path_.size(), res.tracks});
        }
        // decision_ms stays 0: wall-clock is kept out of the deterministic log
        const SeqDecision out = seq.decided(d, st.utime);
        write("MISSION", to_lcm(out.mission), st.utime);
        if (d.done) {
            res.complete = d.objective_met || cfg.plan.planner != PlannerKind::kAdaptive;
            res.end_reason = d.reason;
            return;
        }
        const TrackCommand &tc = out.track;
        sim->command_track(tc);
        write("TRACK", to_lcm(tc), st.utime);
        res.tracks++;
        res.track_list.push_back(
            {tc.track_id, tc.start_x_m, tc.start_y_m, tc.end_x_m, tc.end_y_m, tc.reason, st.utime,
             std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count()});
    }
};

Mission::Mission(const MissionConfig &cfg) : impl_(new Impl(*this, cfg)), cfg_(cfg) {}

Mission::~Mission() = default;

const cov_grid_t *Mission::estimated() const {
    return impl_->est ? impl_->est->live() : nullptr;
}
const cov_grid_t *Mission::believed() const {
    return impl_->bel ? impl_->bel->live() : nullptr;
}
const cov_grid_t *Mission::actual() const {
    return impl_->act ? impl_->act->live() : nullptr;
}
const nav::NavReport &Mission::nav_report() const {
    return impl_->report;
}

const cov_region_t *Mission::region() const {
    return impl_->est ? impl_->est->region() : nullptr;
}

void Mission::create_cores() {
    Impl &I = *impl_;
    if (!(cfg_.drop_nav >= 0 && cfg_.drop_nav < 1) ||
        !(cfg_.drop_tiles >= 0 && cfg_.drop_tiles < 1))
        throw std::runtime_error("drop fractions must be in [0, 1)");
    I.sim.reset(new sim::Sim(cfg_.sim));
    I.nav.reset(new nav::NavCore(cfg_.nav, cfg_.origin));
    I.est = MapCore::create(cfg_.map, {});
    MapConfig eval = cfg_.map;
    eval.publish_period_s = 1e9; // evaluation maps publish nothing of use
    I.bel = MapCore::create(eval, {});
    I.act = MapCore::create(eval, {});
    I.plan = PlanCore::create(cfg_.plan);
    I.mirror.set_cold(cov_tile_codec_zstd(), static_cast<int64_t>(cfg_.map.cold_after_s * 1e6),
                      cfg_.map.cold_cache_tiles);
    if (!cfg_.log_path.empty()) {
        I.log.reset(lcm_eventlog_create(cfg_.log_path.c_str(), "w"));
        if (!I.log)
            throw std::runtime_error("cannot create LCM log " + cfg_.log_path);
    }
    // geometric, known before the flight: a bad radius is a set-up failure
    I.res.ideal_lawnmower_m =
        ideal_lawnmower_path_m(cfg_.plan, I.plan->lawnmower_spacing_m(), cfg_.sim.start_x_m,
                               cfg_.sim.start_y_m, vehicle_turn_radius_m(cfg_.sim));
    I.res.planner = planner_name(cfg_.plan.planner);
    I.res.stop_rule = stop_rule_name(cfg_.plan.stop_rule);
    I.res.seed = cfg_.sim.seed;
    I.res.loss.drop_nav = cfg_.drop_nav;
    I.res.loss.drop_tiles = cfg_.drop_tiles;
}

int64_t Mission::fly(int64_t t_start) {
    Impl &I = *impl_;
    I.running = true;
    I.est->on_vehicle(
        to_lcm(VehicleSample{t_start, VehicleEvent::kNone, VehicleMode::kSurfaced, -1, 0.0, 0.0}));
    I.est->publish_now(&I.est_out); // a full first publication: the planner's mirror starts exact
    I.flush_est();
    I.seq.on_start(t_start);
    I.step(true);
    const int64_t step = 100000; // 0.1 s of simulated time per loop
    const int64_t t_max = t_start + static_cast<int64_t>(cfg_.max_mission_s * 1e6);
    int64_t t = t_start;
    while (true) {
        t += step;
        I.sim->step_to(t, I);
        if (I.seq.done() && I.sim->idle())
            break;
        if (t >= t_max) {
            I.res.end_reason = "max mission time reached";
            I.res.complete = false;
            break;
        }
    }
    I.running = false;
    I.est->publish_now(&I.est_out);
    I.flush_est();
    I.repair(I.est->last_utime(), kDecisionRepairRounds);
    return t;
}

void Mission::build_desired() {
    const cov_grid_t *est = impl_->est->live();
    cov_grid_t *g = nullptr;
    check(cov_grid_create(cov_grid_config(est), &g), "cov_grid_create", "desired");
    desired_.reset(g);
    cov_curve_t *c = nullptr;
    check(cov_curve_preset(cfg_.map.default_curve.c_str(), &c),
          ("cov_curve_preset '" + cfg_.map.default_curve + "'").c_str(), "desired");
    const CurvePtr curve(c);
    cov_lookmodel_t *lm = nullptr;
    check(cov_lookmodel_create(curve.get(), &cov_grid_config(g)->levels, &lm),
          "cov_lookmodel_create", "desired");
    const LookModelPtr look(lm);
    for (const auto &tr : impl_->res.track_list) {
        // with cold tiles, what no leg has written for cold_after_s of the tracks'
        // times is kept compressed (all of a big survey at once is GBs)
        check(cov_grid_cool(g, tr.utime, nullptr), "cov_grid_cool", "desired");
        const double len = std::hypot(tr.end_x_m - tr.start_x_m, tr.end_y_m - tr.start_y_m);
        const int n = std::max(2, static_cast<int>(len / 2.0) + 1);
        const double hdg = std::atan2(tr.end_x_m - tr.start_x_m, tr.end_y_m - tr.start_y_m);
        std::vector<cov_pose_sample_t> s(static_cast<size_t>(n));
        for (int i = 0; i < n; i++) {
            const double f = static_cast<double>(i) / (n - 1);
            s[static_cast<size_t>(i)] = {tr.utime + i,
                                         tr.start_x_m + f * (tr.end_x_m - tr.start_x_m),
                                         tr.start_y_m + f * (tr.end_y_m - tr.start_y_m),
                                         hdg,
                                         0,
                                         0,
                                         0};
        }
        check(cov_pass_apply(g, look.get(), s.data(), s.size(), nullptr),
              ("cov_pass_apply of track " + std::to_string(tr.id)).c_str(), "desired");
    }
}

void Mission::evaluate_honesty() {
    // per cell: does the estimate claim P(W >= w_thresh) >= p2 where the
    // actual map (looks from the true path) does not?
    Impl &I = *impl_;
    const cov_region_t *reg = I.est->region();
    const cov_objective_t &obj = cfg_.map.objective;
    const cov_grid_config_t *ge = cov_grid_config(I.est->live());
    const cov_grid_config_t *ga = cov_grid_config(I.act->live());
    std::vector<cov_q16_t> ones_e(static_cast<size_t>(ge->levels.k), COV_Q16_ONE),
        ones_a(static_cast<size_t>(ga->levels.k), COV_Q16_ONE);
    double n = 0, claimed = 0, over = 0, excess = 0;
    for (int32_t iy = 0; iy < ge->height_cells; iy++)
        for (int32_t ix = 0; ix < ge->width_cells; ix++) {
            if (!cov_region_contains_cell(reg, ix, iy))
                continue;
            const cov_q16_t *ce = cov_grid_cell(I.est->live(), ix, iy);
            const cov_q16_t *ca = cov_grid_cell(I.act->live(), ix, iy);
            const double pe = cov_hist_p_ge(&ge->levels, ce ? ce : ones_e.data(), obj.w_thresh);
            const double pa = cov_hist_p_ge(&ga->levels, ca ? ca : ones_a.data(), obj.w_thresh);
            n++;
            if (pe >= obj.p2) {
                claimed++;
                if (pa < obj.p2)
                    over++;
            }
            if (pe > pa)
                excess += pe - pa;
        }
    if (n > 0) {
        I.res.claimed16_frac = claimed / n;
        I.res.overclaim16_frac = over / n;
        I.res.p16_excess_mean = excess / n;
    }
    I.res.overclaim16_of_claimed = claimed > 0 ? over / claimed : 0;
}

void Mission::evaluate() {
    Impl &I = *impl_;
    const cov_region_t *reg = I.est->region();
    const cov_objective_t &obj = cfg_.map.objective;
    cov_criteria_t c;
    check(cov_criteria_eval(desired_.get(), reg, &obj, &c), "cov_criteria_eval", "desired");
    I.res.cov_desired = c.mean;
    check(cov_criteria_eval(I.bel->live(), reg, &obj, &c), "cov_criteria_eval", "believed");
    I.res.cov_believed = c.mean;
    check(cov_criteria_eval(I.est->live(), reg, &obj, &c), "cov_criteria_eval", "estimated");
    I.res.cov_estimated = c.mean;
    I.res.c16_estimated = c.frac16;
    check(cov_criteria_eval(I.act->live(), reg, &obj, &c), "cov_criteria_eval", "actual");
    I.res.cov_actual = c.mean;
    I.res.c16_actual = c.frac16;
    check(cov_criteria_confident_mean(I.est->live(), reg, 1.0 - cfg_.plan.confidence,
                                      &I.res.confident_estimated),
          "cov_criteria_confident_mean", "estimated");
    evaluate_honesty();
    MissionLoss &L = I.res.loss;
    L.gaps_detected = I.mirror.gaps();
    L.tiles_missing_detected = I.mirror.tiles_missing_detected();
    L.tiles_repaired = I.mirror.tiles_repaired();
    L.tiles_cleared = I.mirror.tiles_cleared();
    double sum = 0;
    for (double ms : I.decision_ms) {
        sum += ms;
        I.res.planner_ms_max = std::max(I.res.planner_ms_max, ms);
    }
    I.res.planner_ms_mean = I.decision_ms.empty() ? 0 : sum / I.decision_ms.size();
    I.res.planner_ms_each = I.decision_ms;
}

void Mission::report_path() {
    MissionResult &r = impl_->res;
    r.transit_m = r.path_length_m - r.survey_m;
    r.efficiency = r.path_length_m / r.ideal_lawnmower_m;
}

MissionResult Mission::run() {
    Impl &I = *impl_;
    const auto wall0 = std::chrono::steady_clock::now();
    I.wall0 = wall0;
    create_cores();
    const int64_t t_start = I.sim->utime();
    const int64_t t_end = fly(t_start);
    I.res.loss.final_exact =
        I.mirror.exact() && cov_grid_equal(I.mirror.grid(), I.est->live()) == 1;
    I.res.mission_time_s = static_cast<double>(t_end - t_start) * 1e-6;
    I.res.nav = I.report.totals();
    build_desired();
    evaluate();
    report_path();
    I.log.reset(); // closed: the log is complete on disk
    tracks_ = I.res.track_list;
    I.res.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return I.res;
}

} // namespace cov
