// step_window.hpp - the filter steps since the previous fix, kept for RTS
// smoothing, in a buffer of fixed capacity that never drops a step.
//
// A dive longer than the buffer is not cut: when the buffer is full, pairs of
// neighbouring *prediction-only* steps are merged into one (the transition of
// the pair is F2 F1; the merged step keeps the second step's prediction, which
// already contains the first step's process noise). For a linear-Gaussian model
// the RTS smoother over the merged steps gives exactly the same estimates at
// the steps it keeps, so nothing becomes more confident: the window is only
// sampled more coarsely. Each such merge is counted (`merges`).
//
// No allocation after construction. Smoothing again after another fix reuses
// the gains of the steps that did not change (GainMemo). A step is changed
// only through edit() or edit_newest(), so that the window knows which steps
// changed without comparing their bytes.
#ifndef COV_NAV_STEP_WINDOW_HPP
#define COV_NAV_STEP_WINDOW_HPP

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <vector>

namespace cov::nav {

enum StateIndex : int {
    kX = 0,
    kY = 1,
    kBias = 2,
    kDevCos = 3,
    kDevSin = 4,
    kScale = 5,
    kCurE = 6, ///< the water current, east and north, m/s (see nav_core.hpp)
    kCurN = 7,
    kStateDim = 8
};
using StateVec = Eigen::Matrix<double, kStateDim, 1>;
using StateMat = Eigen::Matrix<double, kStateDim, kStateDim>;

/** One filter step. */
struct Step {
    int64_t utime = 0;
    StateVec x_pred = StateVec::Zero(), x_filt = StateVec::Zero();
    StateMat P_pred = StateMat::Zero(), P_filt = StateMat::Zero();
    StateMat F = StateMat::Identity(); ///< transition from the previous kept step to this one
    double psi_meas = 0.0;             ///< compass heading used, rad
    double psi_var = 0.0;              ///< its variance, rad^2
    bool updated = false;              ///< a measurement changed x_filt (never merged away)
    double q_factor = 1.0; ///< inflation factor the process noise into this step was scaled by
};

class StepWindow {
  public:
    /** Capacity in steps (>= 16). Allocates once. */
    explicit StepWindow(int64_t capacity);

    /** Drop every step and start the window at `s`. */
    void restart(const Step &s);
    /** Append a step; merges old prediction-only steps first when full. */
    void push(const Step &s);
    /** Drop the steps before index i (step i becomes the window's first). */
    void drop_before(int64_t i);
    /** Index of the newest step that carries a measurement, or 0. */
    int64_t last_updated_index() const;

    int64_t size() const { return n_; }
    const Step &at(int64_t i) const { return buf_[static_cast<size_t>(i)]; }
    const Step &newest() const { return buf_[static_cast<size_t>(n_ - 1)]; }
    /** Step i, to be changed: the gains that read it are computed again. */
    Step &edit(int64_t i);
    Step &edit_newest() { return edit(n_ - 1); }
    int64_t merges() const { return merges_; }

    /** RTS pass over the window's first n steps, 1 <= n <= size(): xs[i], Ps[i]
     *  for i < n (sized size()). Steps after n that carry no measurement do not
     *  change these, so n = last_updated_index() + 1 gives the window as it was
     *  at its latest fix. */
    void smooth(int64_t n, std::vector<StateVec> *xs, std::vector<StateMat> *Ps) const;
    /** Smoother gains taken from the memo (below) / computed, since construction. */
    int64_t gains_reused() const { return gains_reused_; }
    int64_t gains_computed() const { return gains_computed_; }

  private:
    void merge_pairs();
    const StateMat &gain_t(size_t i) const;

    /// The smoother gain of the pair (i, i + 1), C^T = P_pred(i+1)^-1 F(i+1)
    /// P_filt(i), with the serials of the two steps it was computed from. A
    /// surfacing smooths the window again at every fix, and only the newest
    /// steps change between fixes: a gain of the same two steps, unchanged
    /// since (the same serials: the same input bits, so the same doubles), is
    /// taken from here; any other is computed again. Not initialised (memo_ok_
    /// says which are), so that its pages are only touched up to the longest
    /// window.
    struct GainMemo {
        GainMemo() {} // no value-initialisation (see above)
        StateMat Ct;
        uint64_t serial_a, serial_b; ///< of steps i and i + 1
    };
    /// A step's content enters the window at a new serial (push, restart, a
    /// merge, edit) and keeps it while it is only moved within the buffer.
    uint64_t next_serial() { return ++serials_; }
    void move_step(size_t to, size_t from);
    std::vector<Step> buf_;
    std::vector<uint64_t> serial_;         ///< per buffer entry, its step's serial
    uint64_t serials_ = 0;                 ///< the last serial handed out
    std::unique_ptr<GainMemo[]> memo_;     ///< capacity entries
    mutable std::vector<uint8_t> memo_ok_; ///< memo_[i] holds a computed gain
    mutable int64_t gains_reused_ = 0, gains_computed_ = 0;
    int64_t n_ = 0;
    int64_t merges_ = 0;
};

} // namespace cov::nav

#endif // COV_NAV_STEP_WINDOW_HPP
