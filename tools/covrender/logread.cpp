// logread.cpp — see logread.hpp.
#include "logread.hpp"

#include "cov/common/lcm_handles.hpp"
#include "cov/wire/lcm_convert.hpp"
#include "cov/wire/tile_codec.hpp"

#include <lcm/eventlog.h>

#include <cov/coverage_tile_t.hpp>
#include <cov/nav_t.hpp>
#include <cov/nav_trajectory_t.hpp>
#include <cov/track_t.hpp>
#include <cov/truth_t.hpp>
#include <cov/vehicle_t.hpp>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <exception>

extern "C" {
#include "libcov/hist.h"
}

namespace cov::render {

namespace {

// The generated decode behind cov::decode_lcm's array-length pre-check.
template <typename T> bool decode(const lcm_eventlog_event_t *ev, T *msg) {
    return ev->datalen >= 0 && cov::decode_lcm(ev->data, static_cast<uint32_t>(ev->datalen), msg);
}

bool fin(double v) {
    return std::isfinite(v);
}

class Reader {
  public:
    Reader(const LogChannels &ch, LogData *out) : ch_(ch), d_(out) {}

    void event(const lcm_eventlog_event_t *ev) {
        ++d_->counters.events;
        const std::string chan(ev->channel, static_cast<size_t>(ev->channellen));
        if (chan == ch_.tile)
            on_tile(ev);
        else if (chan == ch_.track)
            on_track(ev);
        else if (chan == ch_.nav)
            on_nav(ev);
        else if (chan == ch_.truth)
            on_truth(ev);
        else if (chan == ch_.trajectory)
            on_traj(ev);
        else if (chan == ch_.vehicle)
            on_vehicle(ev);
    }

    void finish() {
        if (pending_)
            snapshot();
        if (d_->counters.vehicle_events == 0)
            return; // no VEHICLE: every window counts as a track end
        // Only the windows that closed a finished track are Fig. 9 panels (the
        // surfacing before the first track is a window too).
        std::vector<TrackSnapshot> kept;
        for (TrackSnapshot &s : d_->snapshots)
            if (s.ends_track)
                kept.push_back(std::move(s));
        d_->snapshots = std::move(kept);
    }

  private:
    void on_tile(const lcm_eventlog_event_t *ev) {
        cov::coverage_tile_t m{};
        if (!decode(ev, &m)) {
            ++d_->counters.decode_failures;
            return;
        }
        cov_grid_config_t cfg{};
        if (!cov::tile_format_supported(m, nullptr) ||
            !cov::grid_config_from_tile(m, &cfg, nullptr)) {
            ++d_->counters.tiles_rejected;
            return;
        }
        if (!d_->mirror || !cov::same_grid_geometry(*cov_grid_config(d_->mirror.get()), cfg)) {
            cov_grid_t *g = nullptr;
            if (cov_grid_create(&cfg, &g) != COV_OK) {
                ++d_->counters.tiles_rejected;
                return;
            }
            if (d_->mirror)
                ++d_->counters.mirror_resets;
            d_->mirror.reset(g);
        }
        if (have_seq_ && m.seq > last_seq_ + 1)
            d_->counters.tile_seq_gaps += m.seq - last_seq_ - 1;
        have_seq_ = true;
        last_seq_ = m.seq;
        std::vector<cov_q16_t> q;
        if (!cov::decode_tile_values(m, &q, nullptr)) {
            ++d_->counters.tiles_rejected;
            return;
        }
        if (cov_grid_tile_set(d_->mirror.get(), m.tx, m.ty, q.data()) != COV_OK) {
            ++d_->counters.tiles_rejected;
            return;
        }
        ++d_->counters.tiles_applied;
        d_->mirror_utime = m.utime;
        if (pending_ && m.batch_index == m.batch_size - 1 && m.utime >= pending_utime_)
            snapshot();
    }

    void on_track(const lcm_eventlog_event_t *ev) {
        cov::track_t m{};
        if (!decode(ev, &m)) {
            ++d_->counters.decode_failures;
            return;
        }
        if (m.track_id < 0)
            return; // "stop"
        if (!fin(m.start_x_m) || !fin(m.start_y_m) || !fin(m.end_x_m) || !fin(m.end_y_m)) {
            ++d_->counters.invalid;
            return;
        }
        TrackSeg t{m.track_id, {m.start_x_m, m.start_y_m}, {m.end_x_m, m.end_y_m}};
        last_track_ = t;
        have_track_ = true;
        for (TrackSeg &e : d_->tracks)
            if (e.id == t.id) {
                e = t;
                return;
            }
        d_->tracks.push_back(t);
    }

    void on_nav(const lcm_eventlog_event_t *ev) {
        cov::nav_t m{};
        if (!decode(ev, &m)) {
            ++d_->counters.decode_failures;
            return;
        }
        if (!fin(m.x_m) || !fin(m.y_m)) {
            ++d_->counters.invalid;
            return;
        }
        if (m.status == cov::nav_t::STATUS_UNINITIALISED)
            return;
        d_->estimated.push_back({m.x_m, m.y_m});
        d_->estimated_utime.push_back(m.utime);
    }

    void on_truth(const lcm_eventlog_event_t *ev) {
        cov::truth_t m{};
        if (!decode(ev, &m)) {
            ++d_->counters.decode_failures;
            return;
        }
        if (!fin(m.x_m) || !fin(m.y_m)) {
            ++d_->counters.invalid;
            return;
        }
        d_->truth.push_back({m.x_m, m.y_m});
        d_->truth_utime.push_back(m.utime);
    }

    void on_vehicle(const lcm_eventlog_event_t *ev) {
        cov::vehicle_t m{};
        if (!decode(ev, &m)) {
            ++d_->counters.decode_failures;
            return;
        }
        ++d_->counters.vehicle_events;
        if (m.event != cov::vehicle_t::EVENT_TRACK_FINISHED)
            return;
        ++d_->counters.tracks_finished;
        awaiting_end_ = true;
        finished_utime_ = m.utime;
        finished_track_id_ = m.track_id;
    }

    // covmission's and covplan's rule: the first window publication that
    // reaches the track-finished time is that track's end.
    void match_track_end(const cov::nav_trajectory_t &m, TrackSnapshot *s) {
        if (!awaiting_end_ || m.window_end_utime < finished_utime_)
            return;
        awaiting_end_ = false;
        s->ends_track = true;
        for (const TrackSeg &t : d_->tracks)
            if (t.id == finished_track_id_) {
                s->track = t;
                s->has_track = true;
            }
    }

    void on_traj(const lcm_eventlog_event_t *ev) {
        cov::nav_trajectory_t m{};
        if (!decode(ev, &m)) {
            ++d_->counters.decode_failures;
            return;
        }
        ++d_->counters.trajectories;
        if (!d_->snapshots.empty() && d_->snapshots.back().window_id == m.window_id) {
            // covnav re-publishes a window extended to each fix of one surfacing
            // (about 1 Hz): the same track's end, so the same panel, now showing
            // the latest version. The track stays the one of the first
            // publication (the planner may already have sent the next one)
            // unless this version is the first to reach a finished track.
            TrackSnapshot &s = d_->snapshots.back();
            s.utime = m.utime;
            paths_until(m.utime, &s);
            match_track_end(m, &s);
            pending_ = true;
            pending_utime_ = m.utime;
            return;
        }
        if (pending_)
            snapshot(); // the previous window's fold never showed up
        pending_ = true;
        pending_utime_ = m.utime;
        TrackSnapshot s;
        s.window_id = m.window_id;
        s.utime = m.utime;
        s.has_track = have_track_;
        if (have_track_)
            s.track = last_track_;
        paths_until(m.utime, &s);
        match_track_end(m, &s);
        d_->snapshots.push_back(std::move(s));
    }

    // The true and estimated paths up to utime_us, into *s.
    void paths_until(std::int64_t utime_us, TrackSnapshot *s) const {
        s->truth.clear();
        s->estimated.clear();
        for (size_t i = 0; i < d_->truth.size(); ++i)
            if (d_->truth_utime[i] <= utime_us)
                s->truth.push_back(d_->truth[i]);
        for (size_t i = 0; i < d_->estimated.size(); ++i)
            if (d_->estimated_utime[i] <= utime_us)
                s->estimated.push_back(d_->estimated[i]);
    }

    void snapshot() {
        pending_ = false;
        TrackSnapshot &s = d_->snapshots.back();
        s.map_utime = d_->mirror_utime;
        s.grid.reset();
        if (d_->mirror) {
            cov_grid_t *c = nullptr;
            if (cov_grid_clone(d_->mirror.get(), &c) == COV_OK)
                s.grid.reset(c);
        }
    }

    const LogChannels &ch_;
    LogData *d_;
    bool pending_ = false;
    std::int64_t pending_utime_ = 0;
    bool have_track_ = false;
    TrackSeg last_track_;
    bool awaiting_end_ = false; // a track finished and no window has reached it yet
    std::int64_t finished_utime_ = 0;
    std::int64_t finished_track_id_ = -1;
    bool have_seq_ = false;
    std::int64_t last_seq_ = 0;
};

} // namespace

bool read_log(const std::string &path, const LogChannels &ch, LogData *out, std::string *err) {
    cov::EventLogPtr log(lcm_eventlog_create(path.c_str(), "r"));
    if (!log) {
        if (err)
            *err = "cannot open LCM log '" + path + "': " + std::strerror(errno);
        return false;
    }
    *out = LogData{};
    Reader r(ch, out);
    for (;;) {
        cov::EventPtr ev(lcm_eventlog_read_next_event(log.get()));
        if (!ev)
            break;
        r.event(ev.get());
    }
    r.finish();
    return true;
}

} // namespace cov::render
