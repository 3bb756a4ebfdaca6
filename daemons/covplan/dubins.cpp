// dubins.cpp - see dubins.hpp.
//
// The closed forms are Shkel & Lumelsky's (2001), in the usual normalised
// frame: the start at the origin heading alpha, the goal at (d, 0) heading
// beta, lengths in units of the radius, angles counter-clockwise from the
// line joining them. Compass headings are converted to that (mathematical)
// convention on the way in; a left (port) turn is counter-clockwise in both.
#include "dubins.hpp"

#include <cmath>

namespace cov {

namespace {

constexpr double kTwoPi = 2.0 * M_PI;

// In [0, 2 pi); within 1e-10 rad below 2 pi is 0, so that rounding never
// turns a zero arc into a full circle (a 2 pi r error).
double mod2pi(double a) {
    double m = std::fmod(a, kTwoPi);
    if (m < 0)
        m += kTwoPi;
    return m > kTwoPi - 1e-10 ? 0.0 : m;
}

// Compass heading -> angle counter-clockwise from east, and back.
double math_angle(double compass_rad) {
    return M_PI / 2 - compass_rad;
}
double compass_angle(double math_rad) {
    return mod2pi(M_PI / 2 - math_rad);
}

// The normalised problem and its trigonometry, shared by the six words.
struct Norm {
    double a, b, d;             // alpha, beta, distance / radius
    double sa, sb, ca, cb, cab; // sin a, sin b, cos a, cos b, cos(a - b)
};

// One word's three normalised segment lengths; false if it does not exist.
using WordFn = bool (*)(const Norm &, double t[3]);

bool lsl(const Norm &n, double t[3]) {
    const double p2 = 2 + n.d * n.d - 2 * n.cab + 2 * n.d * (n.sa - n.sb);
    if (p2 < 0)
        return false;
    const double th = std::atan2(n.cb - n.ca, n.d + n.sa - n.sb);
    t[0] = mod2pi(th - n.a);
    t[1] = std::sqrt(p2);
    t[2] = mod2pi(n.b - th);
    return true;
}

bool rsr(const Norm &n, double t[3]) {
    const double p2 = 2 + n.d * n.d - 2 * n.cab + 2 * n.d * (n.sb - n.sa);
    if (p2 < 0)
        return false;
    const double th = std::atan2(n.ca - n.cb, n.d - n.sa + n.sb);
    t[0] = mod2pi(n.a - th);
    t[1] = std::sqrt(p2);
    t[2] = mod2pi(th - n.b);
    return true;
}

bool lsr(const Norm &n, double t[3]) {
    const double p2 = -2 + n.d * n.d + 2 * n.cab + 2 * n.d * (n.sa + n.sb);
    if (p2 < 0)
        return false;
    const double p = std::sqrt(p2);
    const double th = std::atan2(-n.ca - n.cb, n.d + n.sa + n.sb) - std::atan2(-2.0, p);
    t[0] = mod2pi(th - n.a);
    t[1] = p;
    t[2] = mod2pi(th - n.b);
    return true;
}

bool rsl(const Norm &n, double t[3]) {
    const double p2 = -2 + n.d * n.d + 2 * n.cab - 2 * n.d * (n.sa + n.sb);
    if (p2 < 0)
        return false;
    const double p = std::sqrt(p2);
    const double th = std::atan2(n.ca + n.cb, n.d - n.sa - n.sb) - std::atan2(2.0, p);
    t[0] = mod2pi(n.a - th);
    t[1] = p;
    t[2] = mod2pi(n.b - th);
    return true;
}

bool rlr(const Norm &n, double t[3]) {
    const double c = (6 - n.d * n.d + 2 * n.cab + 2 * n.d * (n.sa - n.sb)) / 8;
    if (std::fabs(c) > 1)
        return false;
    const double phi = std::atan2(n.ca - n.cb, n.d - n.sa + n.sb);
    t[1] = mod2pi(kTwoPi - std::acos(c));
    t[0] = mod2pi(n.a - phi + t[1] / 2);
    t[2] = mod2pi(n.a - n.b - t[0] + t[1]);
    return true;
}

bool lrl(const Norm &n, double t[3]) {
    const double c = (6 - n.d * n.d + 2 * n.cab + 2 * n.d * (n.sb - n.sa)) / 8;
    if (std::fabs(c) > 1)
        return false;
    const double phi = std::atan2(n.ca - n.cb, n.d + n.sa - n.sb);
    t[1] = mod2pi(kTwoPi - std::acos(c));
    t[0] = mod2pi(-n.a - phi + t[1] / 2);
    t[2] = mod2pi(n.b - n.a - t[0] + t[1]);
    return true;
}

const WordFn kWords[6] = {lsl, rsr, lsr, rsl, rlr, lrl};
// Each word's segments: +1 left arc, -1 right arc, 0 straight.
const int kTurns[6][3] = {{1, 0, 1}, {-1, 0, -1}, {1, 0, -1}, {-1, 0, 1}, {-1, 1, -1}, {1, -1, 1}};

Norm normalise(const Pose2 &from, const Pose2 &to, double r) {
    const double dx = to.x_m - from.x_m, dy = to.y_m - from.y_m;
    const double th = std::atan2(dy, dx);
    Norm n;
    n.d = std::hypot(dx, dy) / r;
    n.a = mod2pi(math_angle(from.heading_rad) - th);
    n.b = mod2pi(math_angle(to.heading_rad) - th);
    n.sa = std::sin(n.a);
    n.sb = std::sin(n.b);
    n.ca = std::cos(n.a);
    n.cb = std::cos(n.b);
    n.cab = std::cos(n.a - n.b);
    return n;
}

bool finite_pose(const Pose2 &p) {
    return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.heading_rad);
}

// Advance (x, y, math angle th) by len along a segment of kind turn.
void advance(double r, int turn, double len, double *x, double *y, double *th) {
    if (turn == 0) {
        *x += len * std::cos(*th);
        *y += len * std::sin(*th);
        return;
    }
    // centre = p + turn * r * n(th), n = left normal (-sin, cos)
    const double cx = *x - turn * r * std::sin(*th), cy = *y + turn * r * std::cos(*th);
    *th += turn * len / r;
    *x = cx + turn * r * std::sin(*th);
    *y = cy - turn * r * std::cos(*th);
}

} // namespace

const char *dubins_word_name(int word) {
    static const char *const kNames[6] = {"LSL", "RSR", "LSR", "RSL", "RLR", "LRL"};
    return word >= 0 && word < 6 ? kNames[word] : "?";
}

DubinsPath dubins_shortest(const Pose2 &from, const Pose2 &to, double radius_m) {
    DubinsPath best;
    if (!finite_pose(from) || !finite_pose(to) || !std::isfinite(radius_m) || radius_m <= 0)
        return best;
    best.radius_m = radius_m;
    const Norm n = normalise(from, to, radius_m);
    if (n.d == 0 && mod2pi(n.a - n.b) == 0) { // the same pose: atan2(0, 0) has no direction
        best.word = kLSL;
        return best;
    }
    double best_len = INFINITY;
    for (int w = 0; w < 6; w++) {
        double t[3];
        if (!kWords[w](n, t))
            continue;
        const double len = t[0] + t[1] + t[2];
        if (len < best_len) {
            best_len = len;
            best.word = w;
            for (int i = 0; i < 3; i++)
                best.segment_m[i] = t[i] * radius_m;
        }
    }
    if (best.word >= 0)
        best.length_m = best_len * radius_m;
    else
        best.radius_m = 0;
    return best;
}

Pose2 dubins_pose_at(const Pose2 &from, const DubinsPath &p, double s_m) {
    if (p.word < 0 || p.word > 5)
        return from;
    double x = from.x_m, y = from.y_m, th = math_angle(from.heading_rad);
    double left = std::fmax(0.0, s_m);
    for (int i = 0; i < 3 && left > 0; i++) {
        const double len = std::fmin(left, p.segment_m[i]);
        advance(p.radius_m, kTurns[p.word][i], len, &x, &y, &th);
        left -= len;
    }
    Pose2 out;
    out.x_m = x;
    out.y_m = y;
    out.heading_rad = compass_angle(th);
    return out;
}

std::vector<Pose2> dubins_points(const Pose2 &from, const DubinsPath &p, double step_m) {
    std::vector<Pose2> out;
    if (p.word < 0 || !(step_m > 0))
        return out;
    const int n = static_cast<int>(std::ceil(p.length_m / step_m));
    for (int i = 0; i < n; i++)
        out.push_back(dubins_pose_at(from, p, i * step_m));
    out.push_back(dubins_pose_at(from, p, p.length_m));
    return out;
}

} // namespace cov
