#include "covnav/step_window.hpp"

#include <algorithm>
#include <stdexcept>

namespace cov::nav {

StepWindow::StepWindow(int64_t capacity) {
    if (capacity < 16)
        throw std::invalid_argument("nav: window capacity below 16 steps");
    buf_.resize(static_cast<size_t>(capacity));
    serial_.assign(static_cast<size_t>(capacity), 0);
    memo_.reset(new GainMemo[static_cast<size_t>(capacity)]);
    memo_ok_.assign(static_cast<size_t>(capacity), 0);
}

// C^T = P_p(i+1)^-1 F(i+1) P_f(i), from the memo if neither step changed since.
const StateMat &StepWindow::gain_t(size_t i) const {
    const Step &a = buf_[i];
    const Step &b = buf_[i + 1];
    GainMemo &m = memo_[i];
    if (memo_ok_[i] && m.serial_a == serial_[i] && m.serial_b == serial_[i + 1]) {
        ++gains_reused_;
        return m.Ct;
    }
    const StateMat FP = b.F.lazyProduct(a.P_filt); // as F * P_filt (see smooth())
    m.Ct = b.P_pred.ldlt().solve(FP);
    m.serial_a = serial_[i];
    m.serial_b = serial_[i + 1];
    memo_ok_[i] = 1;
    ++gains_computed_;
    return m.Ct;
}

Step &StepWindow::edit(int64_t i) {
    const size_t k = static_cast<size_t>(i);
    serial_[k] = next_serial();
    return buf_[k];
}

void StepWindow::move_step(size_t to, size_t from) {
    buf_[to] = buf_[from];
    serial_[to] = serial_[from];
}

void StepWindow::restart(const Step &s) {
    n_ = 1;
    buf_[0] = s;
    serial_[0] = next_serial();
}

void StepWindow::drop_before(int64_t i) {
    if (i <= 0 || i >= n_)
        return;
    // the memo follows its steps: the kept pairs' gains stay valid
    for (int64_t k = i; k < n_; k++) {
        const size_t to = static_cast<size_t>(k - i), from = static_cast<size_t>(k);
        move_step(to, from);
        if (k + 1 < n_) {
            memo_[to] = memo_[from];
            memo_ok_[to] = memo_ok_[from];
        }
    }
    n_ -= i;
}

int64_t StepWindow::last_updated_index() const {
    for (int64_t k = n_ - 1; k > 0; k--)
        if (buf_[static_cast<size_t>(k)].updated)
            return k;
    return 0;
}

void StepWindow::push(const Step &s) {
    if (n_ == static_cast<int64_t>(buf_.size()))
        merge_pairs();
    if (n_ == static_cast<int64_t>(buf_.size())) {
        // every step carries a measurement: keep the newest half (cannot happen
        // during a dive, where only the window's first step is updated)
        const int64_t keep = n_ / 2;
        for (int64_t i = 0; i < keep; i++)
            move_step(static_cast<size_t>(i), static_cast<size_t>(n_ - keep + i));
        n_ = keep;
        merges_++;
    }
    serial_[static_cast<size_t>(n_)] = next_serial();
    buf_[static_cast<size_t>(n_++)] = s;
}

// Step i (prediction only: x_filt = x_pred, P_filt = P_pred) is folded into
// step i + 1: the pair's transition is F(i+1) F(i), and P_pred(i+1) already
// equals F(i+1) F(i) P_filt(i-1) (..)^T + F(i+1) Q(i) F(i+1)^T + Q(i+1).
void StepWindow::merge_pairs() {
    int64_t out = 1; // the first step (the previous fix) is always kept
    int64_t i = 1;
    while (i < n_) {
        const Step &a = buf_[static_cast<size_t>(i)];
        if (!a.updated && i + 1 < n_) {
            Step b = buf_[static_cast<size_t>(i + 1)];
            b.F = b.F * a.F;
            b.q_factor = std::min(a.q_factor, b.q_factor); // the pair's noise: the smaller
            serial_[static_cast<size_t>(out)] = next_serial();
            buf_[static_cast<size_t>(out++)] = b;
            i += 2;
        } else {
            move_step(static_cast<size_t>(out++), static_cast<size_t>(i));
            i += 1;
        }
    }
    if (out < n_)
        merges_++;
    n_ = out;
}

void StepWindow::smooth(int64_t n, std::vector<StateVec> *xs, std::vector<StateMat> *Ps) const {
    if (n < 1 || n > n_)
        throw std::invalid_argument("nav: smoothing outside the window");
    (*xs)[static_cast<size_t>(n - 1)] = buf_[static_cast<size_t>(n - 1)].x_filt;
    (*Ps)[static_cast<size_t>(n - 1)] = buf_[static_cast<size_t>(n - 1)].P_filt;
    for (int64_t k = n - 2; k >= 0; --k) {
        const size_t i = static_cast<size_t>(k);
        const Step &a = buf_[i];
        const Step &b = buf_[i + 1];
        // C = P_f(k) F(k+1)^T P_p(k+1)^-1  <=>  C^T = P_p(k+1)^-1 F(k+1) P_f(k)
        const StateMat &Ct = gain_t(i);
        const StateMat C = Ct.transpose();
        (*xs)[i] = a.x_filt + C * ((*xs)[i + 1] - b.x_pred);
        // Eigen's coefficient-based product: each element the same sum in the
        // same order as its blocked one gives for 8 x 8 (test_step_window
        // checks against operator*), without the blocking's packing and setup.
        const StateMat CD = C.lazyProduct((*Ps)[i + 1] - b.P_pred);
        const StateMat CDCt = CD.lazyProduct(Ct);
        StateMat P = a.P_filt + CDCt;
        (*Ps)[i] = 0.5 * (P + P.transpose());
    }
}

} // namespace cov::nav
