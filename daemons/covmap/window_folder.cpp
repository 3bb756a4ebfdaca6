// window_folder.cpp - see window_folder.hpp.
#include "window_folder.hpp"

#include "cov/common/samples.hpp"

#include <algorithm>

namespace cov {
namespace {

cov_pose_sample_t interp(const cov_pose_sample_t &a, const cov_pose_sample_t &b, int64_t t) {
    if (b.utime == a.utime)
        return a;
    const double f = static_cast<double>(t - a.utime) / static_cast<double>(b.utime - a.utime);
    cov_pose_sample_t s;
    s.utime = t;
    s.x_m = a.x_m + f * (b.x_m - a.x_m);
    s.y_m = a.y_m + f * (b.y_m - a.y_m);
    s.heading_rad = a.heading_rad + f * wrap_pi(b.heading_rad - a.heading_rad);
    s.cov_xx_m2 = a.cov_xx_m2 + f * (b.cov_xx_m2 - a.cov_xx_m2);
    s.cov_xy_m2 = a.cov_xy_m2 + f * (b.cov_xy_m2 - a.cov_xy_m2);
    s.cov_yy_m2 = a.cov_yy_m2 + f * (b.cov_yy_m2 - a.cov_yy_m2);
    return s;
}

// Pose of a time-ordered trajectory at time t (t within its span).
cov_pose_sample_t at_time(const std::vector<cov_pose_sample_t> &tr, int64_t t) {
    auto it = std::lower_bound(tr.begin(), tr.end(), t,
                               [](const cov_pose_sample_t &s, int64_t v) { return s.utime < v; });
    if (it == tr.begin())
        return tr.front();
    if (it == tr.end())
        return tr.back();
    if (it->utime == t)
        return *it;
    return interp(*(it - 1), *it, t);
}

} // namespace

WindowFolder::WindowFolder(GridPtr base, LookModels &models)
    : base_(std::move(base)), models_(models) {
    const size_t n = static_cast<size_t>(cov_grid_tiles_x(base_.get())) *
                     static_cast<size_t>(cov_grid_tiles_y(base_.get()));
    undo_mark_.assign(n, 0);
    tile_values_ = static_cast<size_t>(COV_TILE_CELLS) *
                   static_cast<size_t>(cov_grid_config(base_.get())->levels.k);
}

std::string WindowFolder::undo(std::vector<Leg> *legs) {
    std::string err;
    const size_t TX = static_cast<size_t>(cov_grid_tiles_x(base_.get()));
    for (const Undo &u : undo_) {
        const int32_t tx = static_cast<int32_t>(u.tile % TX);
        const int32_t ty = static_cast<int32_t>(u.tile / TX);
        cov_status_t st = COV_OK;
        if (u.bytes.empty()) {
            st = cov_grid_tile_drop(base_.get(), tx, ty);
        } else if (u.bytes.size() < tile_values_ * sizeof(cov_q16_t)) {
            // the base codec's bytes: restored cold, not inflated (a 2 km leg's
            // undo restores ~2000 tiles; the refold inflates those it writes)
            st = cov_grid_tile_set_cold(base_.get(), tx, ty, u.bytes.data(), u.bytes.size());
        } else {
            st = cov_grid_tile_set(base_.get(), tx, ty,
                                   reinterpret_cast<const cov_q16_t *>(u.bytes.data()));
        }
        if (st != COV_OK)
            err = "out of memory restoring the base";
        undone_.push_back(u.tile);
    }
    clear_undo();
    *legs = std::move(last_legs_);
    last_legs_.clear();
    return err;
}

std::string WindowFolder::fold(std::vector<Leg> legs, const std::vector<cov_pose_sample_t> &tr,
                               int64_t window_id, bool redo) {
    std::string err;
    if (redo) {
        std::vector<Leg> prev;
        err = undo(&prev);
        legs.insert(legs.begin(), prev.begin(), prev.end());
    }
    clear_undo();
    cov_grid_set_write_hook(base_.get(), &WindowFolder::journal_hook, this);
    for (const Leg &leg : legs) {
        std::string e = fold_leg(leg, tr, window_id);
        if (!e.empty())
            err = std::move(e);
    }
    cov_grid_set_write_hook(base_.get(), nullptr, nullptr);
    std::vector<size_t> changed = std::move(undone_);
    undone_.clear();
    for (const Undo &u : undo_)
        changed.push_back(u.tile);
    std::sort(changed.begin(), changed.end());
    changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
    fold_tiles_ = std::move(changed);
    last_legs_ = std::move(legs);
    if (!redo)
        ++windows_folded_;
    last_window_ = window_id;
    return err;
}

std::string WindowFolder::fold_leg(const Leg &leg, const std::vector<cov_pose_sample_t> &tr,
                                   int64_t window) {
    Leg fin;
    fin.window_id = leg.window_id;
    fin.curve = leg.curve;
    const int64_t t0 = leg.samples.front().utime, t1 = leg.samples.back().utime;
    if (leg.window_id == window && tr.empty())
        return ""; // a void window (covnav reset): where the vehicle was is not known
    if (leg.window_id == window && t0 >= tr.front().utime && t1 <= tr.back().utime) {
        fin.samples.push_back(at_time(tr, t0));
        for (const auto &s : tr)
            if (s.utime > t0 && s.utime < t1)
                fin.samples.push_back(s);
        fin.samples.push_back(at_time(tr, t1));
    } else {
        fin.samples = leg.samples; // not covered by the smoothed window: filtered poses
    }
    fin.axis_heading_rad = fin.samples.front().heading_rad;
    double first = 0, last = 0;
    cov_status_t st = cov_pass_axis_from_heading(fin.samples.front().x_m, fin.samples.front().y_m,
                                                 fin.axis_heading_rad, &fin.axis);
    if (st == COV_OK)
        st = cov_pass_span_m(fin.samples.data(), fin.samples.size(), &fin.axis, &first, &last);
    fin.a_done_m = last;
    if (st == COV_OK)
        st = apply_leg(base_.get(), models_, fin, true, false);
    if (st != COV_OK)
        return std::string("pass update failed: ") + cov_status_str(st);
    return "";
}

void WindowFolder::defer_redo(std::vector<cov_pose_sample_t> tr) {
    pending_redo_ = std::move(tr);
    has_pending_redo_ = true;
}

std::vector<cov_pose_sample_t> WindowFolder::take_pending_redo() {
    has_pending_redo_ = false;
    return pending_redo_;
}

bool WindowFolder::restore(const cov_grid_t *base, int64_t last_window_id) {
    if (!base || cov_grid_assign(base_.get(), base) != COV_OK)
        return false;
    last_window_ = last_window_id;
    last_legs_.clear();
    clear_undo();
    fold_tiles_.clear();
    has_pending_redo_ = false;
    return true;
}

void WindowFolder::journal_hook(void *ctx, int32_t tx, int32_t ty, const cov_q16_t *old) {
    WindowFolder *f = static_cast<WindowFolder *>(ctx);
    const size_t i =
        static_cast<size_t>(ty) * static_cast<size_t>(cov_grid_tiles_x(f->base_.get())) +
        static_cast<size_t>(tx);
    if (f->undo_mark_[i])
        return; // its content before the fold is kept already
    f->undo_mark_[i] = 1;
    f->journal(i, old);
}

void WindowFolder::journal(size_t tile, const cov_q16_t *old) {
    Undo u;
    u.tile = tile;
    if (old) {
        const size_t n = tile_values_ * sizeof(cov_q16_t);
        const cov_tile_codec_t *z = cov_grid_config(base_.get())->cold_codec;
        size_t len = 0;
        if (z) {
            z_scratch_.resize(z->bound(n));
            z_work_.resize(n);
            len = z->compress(old, n, z_scratch_.data(), z_scratch_.size(), z_work_.data());
        }
        const bool compressed = len > 0 && len < n; // else its n bytes as they are
        const uint8_t *src =
            compressed ? z_scratch_.data() : reinterpret_cast<const uint8_t *>(old);
        u.bytes.assign(src, src + (compressed ? len : n));
    }
    undo_.push_back(std::move(u));
}

void WindowFolder::clear_undo() {
    for (const Undo &u : undo_)
        undo_mark_[u.tile] = 0;
    undo_.clear();
}

size_t WindowFolder::undo_bytes() const {
    size_t b = undo_mark_.size();
    for (const Undo &u : undo_)
        b += sizeof u + u.bytes.size();
    return b;
}

bool WindowFolder::check(std::string *why) const {
    size_t marked = 0;
    for (uint8_t m : undo_mark_)
        marked += m;
    const char *w = nullptr;
    if (marked != undo_.size())
        w = "undo journal marks and entries disagree";
    for (const Undo &u : undo_)
        if (!std::binary_search(fold_tiles_.begin(), fold_tiles_.end(), u.tile))
            w = "undo journal holds a tile the last fold did not write";
    if (w && why)
        *why = w;
    return w == nullptr;
}

} // namespace cov
