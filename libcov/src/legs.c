/*
 * legs.c — survey lines clipped to the workspace, and its long axis.
 * Conventions and the boundary rule: legs.h.
 */
#include "libcov/legs.h"

#include <math.h>
#include <stdlib.h>

#define COV_LEGS_PI 3.14159265358979323846

static int frame_ok(const cov_survey_frame_t *f) {
    return f && isfinite(f->origin_x_m) && isfinite(f->origin_y_m) && isfinite(f->heading_rad);
}

/* sin and cos of the heading, exact (0, +-1) within 1e-12 rad of a multiple
 * of 90 deg: sin(pi/2) is exact in doubles but cos(pi/2) is 6e-17, which would
 * move a vertex of an axis-aligned workspace off a line through it (the
 * boundary rule of legs.h is exact only on exact coordinates). 1e-12 rad moves
 * a point 1e5 m away by 1e-7 m. */
static void heading_sincos(double heading_rad, double *sn, double *cs) {
    const double q = heading_rad / (0.5 * COV_LEGS_PI);
    const double k = nearbyint(q);
    if (fabs(q - k) * 0.5 * COV_LEGS_PI < 1e-12 && fabs(k) < 1e9) {
        static const double kSin[4] = {0.0, 1.0, 0.0, -1.0}, kCos[4] = {1.0, 0.0, -1.0, 0.0};
        const long long m = ((long long)k % 4 + 4) % 4;
        *sn = kSin[m];
        *cs = kCos[m];
        return;
    }
    *sn = sin(heading_rad);
    *cs = cos(heading_rad);
}

/* p - o in the survey frame of heading (sn, cs) = (sin, cos). */
static void project(const cov_survey_frame_t *f, double sn, double cs, double x_m, double y_m,
                    double *s_m, double *c_m) {
    const double dx = x_m - f->origin_x_m, dy = y_m - f->origin_y_m;
    *s_m = sn * dx + cs * dy;
    *c_m = cs * dx - sn * dy;
}

void cov_survey_from_local(const cov_survey_frame_t *f, double x_m, double y_m, double *s_m,
                           double *c_m) {
    double sn, cs;
    heading_sincos(f->heading_rad, &sn, &cs);
    project(f, sn, cs, x_m, y_m, s_m, c_m);
}

void cov_survey_to_local(const cov_survey_frame_t *f, double s_m, double c_m, double *x_m,
                         double *y_m) {
    double sn, cs;
    heading_sincos(f->heading_rad, &sn, &cs);
    *x_m = f->origin_x_m + s_m * sn + c_m * cs;
    *y_m = f->origin_y_m + s_m * cs - c_m * sn;
}

cov_status_t cov_workspace_survey_extent(const cov_workspace_t *ws, const cov_survey_frame_t *f,
                                         double *s_min_m, double *s_max_m, double *c_min_m,
                                         double *c_max_m) {
    if (!ws || !frame_ok(f))
        return COV_EINVAL;
    size_t n = 0;
    const double *xy = cov_workspace_ring(ws, 0, &n);
    double s0 = INFINITY, s1 = -INFINITY, c0 = INFINITY, c1 = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        double s, c;
        cov_survey_from_local(f, xy[2 * i], xy[2 * i + 1], &s, &c);
        s0 = fmin(s0, s);
        s1 = fmax(s1, s);
        c0 = fmin(c0, c);
        c1 = fmax(c1, c);
    }
    if (s_min_m)
        *s_min_m = s0;
    if (s_max_m)
        *s_max_m = s1;
    if (c_min_m)
        *c_min_m = c0;
    if (c_max_m)
        *c_max_m = c1;
    return COV_OK;
}

static int cmp_double(const void *a, const void *b) {
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Along-track positions where the line c = d crosses the rings' edges. A
 * vertex with c == d is on the port side (c <= d), so an edge crosses iff its
 * ends are on different sides of that rule; interpolating from the end with
 * the smaller c makes the answer independent of the edge's direction. */
static size_t line_crossings(const cov_workspace_t *ws, const cov_survey_frame_t *f, double d,
                             double *s_out) {
    double sn, cs;
    heading_sincos(f->heading_rad, &sn, &cs);
    size_t k = 0;
    for (size_t r = 0; r < cov_workspace_ring_count(ws); r++) {
        size_t n = 0;
        const double *xy = cov_workspace_ring(ws, r, &n);
        for (size_t i = 0; i < n; i++) {
            const size_t j = (i + 1) % n;
            double sa, ca, sb, cb;
            project(f, sn, cs, xy[2 * i], xy[2 * i + 1], &sa, &ca);
            project(f, sn, cs, xy[2 * j], xy[2 * j + 1], &sb, &cb);
            ca -= d;
            cb -= d;
            if ((ca <= 0.0) == (cb <= 0.0))
                continue;
            if (ca > cb) { /* a: the port end */
                double t = sa;
                sa = sb;
                sb = t;
                t = ca;
                ca = cb;
                cb = t;
            }
            s_out[k++] = sa + (sb - sa) * (-ca / (cb - ca));
        }
    }
    return k;
}

static void put_segment(const cov_survey_frame_t *f, double d, double s0, double s1,
                        cov_leg_segment_t *seg) {
    seg->s0_m = s0;
    seg->s1_m = s1;
    cov_survey_to_local(f, s0, d, &seg->x0_m, &seg->y0_m);
    cov_survey_to_local(f, s1, d, &seg->x1_m, &seg->y1_m);
}

cov_status_t cov_leg_clip(const cov_workspace_t *ws, const cov_survey_frame_t *f, double offset_m,
                          cov_leg_segment_t *out, size_t cap, size_t *n_out) {
    if (!ws || !frame_ok(f) || !isfinite(offset_m) || !n_out || (cap > 0 && !out))
        return COV_EINVAL;
    size_t vertices = 0;
    for (size_t r = 0; r < cov_workspace_ring_count(ws); r++) {
        size_t n = 0;
        (void)cov_workspace_ring(ws, r, &n);
        vertices += n;
    }
    double *s = malloc(vertices * sizeof *s);
    if (!s)
        return COV_ENOMEM;
    const size_t k = line_crossings(ws, f, offset_m, s);
    qsort(s, k, sizeof *s, cmp_double);
    /* even-odd: inside on [s[2m], s[2m+1]]; drop slivers, merge touching pieces */
    size_t n = 0;
    double last_s1 = -INFINITY;
    for (size_t m = 0; m + 1 < k; m += 2) {
        const double s0 = s[m], s1 = s[m + 1];
        if (s1 - s0 < COV_LEG_MIN_M)
            continue;
        if (n > 0 && s0 - last_s1 < COV_LEG_MIN_M) {
            if (n <= cap)
                put_segment(f, offset_m, out[n - 1].s0_m, s1, &out[n - 1]);
        } else {
            if (n < cap)
                put_segment(f, offset_m, s0, s1, &out[n]);
            n++;
        }
        last_s1 = s1;
    }
    free(s);
    *n_out = n;
    return n > cap ? COV_ERANGE : COV_OK;
}

/* z of (b - a) x (c - a): > 0 when a, b, c turn counter-clockwise. */
static double cross3(const double *a, const double *b, const double *c) {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

static int cmp_point(const void *pa, const void *pb) {
    const double *a = pa, *b = pb;
    if (a[0] != b[0])
        return (a[0] > b[0]) - (a[0] < b[0]);
    return (a[1] > b[1]) - (a[1] < b[1]);
}

/* Convex hull of n points (sorted in place), counter-clockwise without
 * collinear points, into hull (room for n + 1 points); returns its size. */
static size_t convex_hull(double *pts, size_t n, double *hull) {
    qsort(pts, n, 2 * sizeof *pts, cmp_point);
    size_t h = 0;
    for (size_t pass = 0; pass < 2; pass++) { /* lower chain, then upper */
        const size_t base = h;
        for (size_t t = 0; t < n; t++) {
            const double *p = pass == 0 ? &pts[2 * t] : &pts[2 * (n - 1 - t)];
            while (h >= base + 2 && cross3(&hull[2 * (h - 2)], &hull[2 * (h - 1)], p) <= 0.0)
                h--;
            hull[2 * h] = p[0];
            hull[2 * h + 1] = p[1];
            h++;
        }
        h--; /* the last point starts the other chain */
    }
    return h;
}

/* Distance from the line's north-south direction: 0 for north, pi/2 east. */
static double off_north(double heading_rad) {
    return fmin(heading_rad, COV_LEGS_PI - heading_rad);
}

/* Rotating calipers: for each hull edge the farthest vertex (the antipodal
 * pointer only moves forward), the width = twice the area / edge length. */
static void narrowest_edge(const double *hull, size_t h, double *heading_rad, double *width_m) {
    double best_w = INFINITY, best_h = 0.0;
    size_t j = 1;
    for (size_t i = 0; i < h; i++) {
        const double *a = &hull[2 * i], *b = &hull[2 * ((i + 1) % h)];
        while (cross3(a, b, &hull[2 * ((j + 1) % h)]) > cross3(a, b, &hull[2 * j]))
            j = (j + 1) % h;
        const double len = hypot(b[0] - a[0], b[1] - a[1]);
        const double w = cross3(a, b, &hull[2 * j]) / len;
        double hd = atan2(b[0] - a[0], b[1] - a[1]);
        if (hd < 0.0)
            hd += COV_LEGS_PI;
        if (hd >= COV_LEGS_PI)
            hd -= COV_LEGS_PI;
        const double tie = 1e-9 * fmax(w, best_w < INFINITY ? best_w : w);
        if (w < best_w - tie || (fabs(w - best_w) <= tie && off_north(hd) < off_north(best_h))) {
            best_w = fmin(w, best_w);
            best_h = hd;
        }
    }
    *heading_rad = best_h;
    *width_m = best_w;
}

cov_status_t cov_workspace_long_axis(const cov_workspace_t *ws, double *heading_rad,
                                     double *width_m) {
    if (!ws || !heading_rad)
        return COV_EINVAL;
    size_t n = 0;
    const double *xy = cov_workspace_ring(ws, 0, &n);
    double *pts = malloc(2 * n * sizeof *pts);
    double *hull = malloc(2 * (n + 1) * sizeof *hull);
    if (!pts || !hull) {
        free(pts);
        free(hull);
        return COV_ENOMEM;
    }
    for (size_t i = 0; i < 2 * n; i++)
        pts[i] = xy[i];
    const size_t h = convex_hull(pts, n, hull);
    double hd = 0.0, w = 0.0;
    if (h >= 3)
        narrowest_edge(hull, h, &hd, &w);
    free(pts);
    free(hull);
    if (h < 3)
        return COV_EINVAL; /* cannot happen for a ring of non-zero area */
    *heading_rad = hd;
    if (width_m)
        *width_m = w;
    return COV_OK;
}
