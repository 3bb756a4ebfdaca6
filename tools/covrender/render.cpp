// render.cpp — see render.hpp.
#include "render.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

extern "C" {
#include "libcov/hist.h"
}

namespace cov::render {

// ---- colours -------------------------------------------------------------------

cv::Vec3b viridis_bgr(double t) {
    if (!(t >= 0.0))
        t = 0.0; // also NaN
    if (t > 1.0)
        t = 1.0;
    // Degree-6 polynomial fit of matplotlib's viridis in sRGB (Matt Zucker's
    // fit, public domain): max error below 1/255 per channel.
    static const double c[7][3] = {{0.2777273272234177, 0.005407344544966578, 0.3340998053353061},
                                   {0.1050930431085774, 1.404613529898575, 1.384590162594685},
                                   {-0.3308618287255563, 0.214847559468213, 0.09509516302823659},
                                   {-4.634230498983486, -5.799100973351585, -19.33244095627987},
                                   {6.228269936347081, 14.17993336680509, 56.69055260068105},
                                   {4.776384997670288, -13.74514537774601, -65.35303263337234},
                                   {-5.435455855934631, 4.645852612178535, 26.3124352495832}};
    double rgb[3];
    for (int ch = 0; ch < 3; ++ch) {
        double v = c[6][ch];
        for (int i = 5; i >= 0; --i)
            v = c[i][ch] + t * v;
        v = std::clamp(v, 0.0, 1.0);
        rgb[ch] = v;
    }
    auto u8 = [](double v) { return static_cast<std::uint8_t>(std::lround(v * 255.0)); };
    return {u8(rgb[2]), u8(rgb[1]), u8(rgb[0])};
}

const std::array<cv::Vec3b, 256> &viridis_lut() {
    static const std::array<cv::Vec3b, 256> lut = [] {
        std::array<cv::Vec3b, 256> l{};
        for (int i = 0; i < 256; ++i)
            l[static_cast<size_t>(i)] = viridis_bgr(i / 255.0);
        return l;
    }();
    return lut;
}

double luminance(const cv::Vec3b &bgr) {
    auto lin = [](double v) {
        v /= 255.0;
        return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
    };
    return 0.2126 * lin(bgr[2]) + 0.7152 * lin(bgr[1]) + 0.0722 * lin(bgr[0]);
}

std::uint8_t grey_of_mean(double mean) {
    double t = (mean - 0.5) / 0.5;
    if (!(t >= 0.0))
        t = 0.0;
    if (t > 1.0)
        t = 1.0;
    // Lighter is less coverage: round toward the lighter grey.
    return static_cast<std::uint8_t>(std::ceil(245.0 - 170.0 * t));
}

int lut_index(double v, double lo, double hi) {
    double t = (v - lo) / (hi - lo);
    if (!(t >= 0.0))
        t = 0.0;
    if (t > 1.0)
        t = 1.0;
    // The colour at or below the value, never the next one up.
    return static_cast<int>(std::floor(t * 255.0));
}

// ---- geometry -------------------------------------------------------------------

View view_of_grid(const cov_grid_config_t &cfg, int px_per_cell) {
    if (px_per_cell < 1)
        px_per_cell = 1;
    View v;
    v.x0_m = cfg.origin_x_m;
    v.y0_m = cfg.origin_y_m;
    v.m_per_px = cfg.cell_m / px_per_cell;
    v.cols = cfg.width_cells * px_per_cell;
    v.rows = cfg.height_cells * px_per_cell;
    return v;
}

int auto_px_per_cell(const cov_grid_config_t &cfg, int target_px) {
    int side = std::max(cfg.width_cells, cfg.height_cells);
    if (side < 1)
        return 1;
    return std::clamp(target_px / side, 1, 16);
}

// ---- per-cell fields ------------------------------------------------------------

namespace {
template <typename F> cv::Mat1f per_cell(const cov_grid_t *g, float unseen, F &&fn) {
    const cov_grid_config_t *cfg = cov_grid_config(g);
    const int k = cov_grid_levels_k(g);
    cv::Mat1f out(cfg->height_cells, cfg->width_cells, unseen);
    size_t cursor = 0;
    int32_t tx = 0, ty = 0;
    while (cov_grid_next_tile(g, &cursor, &tx, &ty)) {
        const cov_q16_t *t = cov_grid_tile(g, tx, ty);
        if (!t)
            continue;
        for (int cy = 0; cy < COV_TILE_SIDE; ++cy) {
            const int iy = ty * COV_TILE_SIDE + cy;
            if (iy >= cfg->height_cells)
                break;
            float *row = out[iy];
            for (int cx = 0; cx < COV_TILE_SIDE; ++cx) {
                const int ix = tx * COV_TILE_SIDE + cx;
                if (ix >= cfg->width_cells)
                    break;
                row[ix] = cov_float_at_or_below(
                    fn(&cfg->levels, t + (size_t)((cy * COV_TILE_SIDE) + cx) * (size_t)k));
            }
        }
    }
    return out;
}
} // namespace

cv::Mat1f cell_mean(const cov_grid_t *g) {
    return per_cell(
        g, 0.5f, [](const cov_levels_t *lv, const cov_q16_t *c) { return cov_hist_mean(lv, c); });
}

cv::Mat1f cell_p_ge(const cov_grid_t *g, double w) {
    const float unseen = w <= 0.5 ? 1.0f : 0.0f;
    return per_cell(g, unseen, [w](const cov_levels_t *lv, const cov_q16_t *c) {
        return cov_hist_p_ge(lv, c, w);
    });
}

cv::Mat1b cell_region(const cov_grid_t *g, const cov_region_t *region) {
    const cov_grid_config_t *cfg = cov_grid_config(g);
    cv::Mat1b out(cfg->height_cells, cfg->width_cells, std::uint8_t(1));
    if (!region)
        return out;
    for (int iy = 0; iy < cfg->height_cells; ++iy)
        for (int ix = 0; ix < cfg->width_cells; ++ix)
            out(iy, ix) = cov_region_contains_cell(region, ix, iy) ? 1 : 0;
    return out;
}

// ---- rasters ------------------------------------------------------------------------

namespace {
// Colour of every cell for a layer (row iy = south first).
cv::Mat3b cell_colours(const MapInput &in, Layer layer) {
    const cov_grid_config_t *cfg = cov_grid_config(in.grid);
    const auto &lut = viridis_lut();
    cv::Mat3b out(cfg->height_cells, cfg->width_cells);
    if (layer == Layer::PGe) {
        cv::Mat1f p = cell_p_ge(in.grid, in.obj.w_thresh);
        for (int iy = 0; iy < p.rows; ++iy)
            for (int ix = 0; ix < p.cols; ++ix)
                out(iy, ix) = lut[(size_t)lut_index(p(iy, ix), 0.0, 1.0)];
        return out;
    }
    cv::Mat1f m = cell_mean(in.grid);
    if (layer == Layer::Mean) {
        for (int iy = 0; iy < m.rows; ++iy)
            for (int ix = 0; ix < m.cols; ++ix)
                out(iy, ix) = lut[(size_t)lut_index(m(iy, ix), 0.5, 1.0)];
        return out;
    }
    for (int iy = 0; iy < m.rows; ++iy)
        for (int ix = 0; ix < m.cols; ++ix) {
            const std::uint8_t gv = grey_of_mean(m(iy, ix));
            out(iy, ix) = cv::Vec3b(gv, gv, gv);
        }
    if (layer == Layer::Criterion16) {
        cv::Mat1f p = cell_p_ge(in.grid, in.obj.w_thresh);
        cv::Mat1b reg = cell_region(in.grid, in.region);
        for (int iy = 0; iy < m.rows; ++iy)
            for (int ix = 0; ix < m.cols; ++ix) {
                if (!reg(iy, ix)) {
                    // outside the workspace: faded toward white
                    cv::Vec3b &px = out(iy, ix);
                    const std::uint8_t gv = static_cast<std::uint8_t>(255 - (255 - px[0]) / 3);
                    px = cv::Vec3b(gv, gv, gv);
                } else if (!(static_cast<double>(p(iy, ix)) >= in.obj.p2)) {
                    out(iy, ix) = kFailBgr;
                }
            }
    }
    return out;
}
} // namespace

cv::Mat3b render_raster(const MapInput &in, Layer layer, const View &view) {
    cv::Mat3b out(view.rows, view.cols, kNoDataBgr);
    if (!in.grid || view.rows <= 0 || view.cols <= 0)
        return out;
    const cov_grid_config_t *cfg = cov_grid_config(in.grid);
    const cv::Mat3b cc = cell_colours(in, layer);
    // Separable nearest-cell lookup: a pixel's cell depends on its column
    // (ix) and its row (iy) independently.
    std::vector<int> ix_of(static_cast<size_t>(view.cols)), iy_of(static_cast<size_t>(view.rows));
    for (int c = 0; c < view.cols; ++c) {
        const double x = view.x0_m + (c + 0.5) * view.m_per_px;
        const double fx = std::floor((x - cfg->origin_x_m) / cfg->cell_m);
        ix_of[(size_t)c] = (fx >= 0 && fx < cfg->width_cells) ? static_cast<int>(fx) : -1;
    }
    for (int r = 0; r < view.rows; ++r) {
        const double y = view.y0_m + view.height_m() - (r + 0.5) * view.m_per_px;
        const double fy = std::floor((y - cfg->origin_y_m) / cfg->cell_m);
        iy_of[(size_t)r] = (fy >= 0 && fy < cfg->height_cells) ? static_cast<int>(fy) : -1;
    }
    for (int r = 0; r < view.rows; ++r) {
        const int iy = iy_of[(size_t)r];
        if (iy < 0)
            continue;
        const cv::Vec3b *src = cc[iy];
        cv::Vec3b *dst = out[r];
        for (int c = 0; c < view.cols; ++c) {
            const int ix = ix_of[(size_t)c];
            if (ix >= 0)
                dst[c] = src[ix];
        }
    }
    return out;
}

// ---- drawing helpers ---------------------------------------------------------------------

namespace {
constexpr int kShift = 4; // fixed-point bits for sub-pixel line drawing
const int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTextScale = 0.42;
constexpr double kTitleScale = 0.55;
const cv::Scalar kInk{30, 30, 30};

cv::Point fixpt(const View &v, double x_m, double y_m, cv::Point offset) {
    const cv::Point2d p = v.to_px(x_m, y_m);
    // to_px puts pixel centres at k + 0.5; OpenCV's integer coordinate k is a
    // pixel centre.
    return {static_cast<int>(std::lround((p.x - 0.5 + offset.x) * (1 << kShift))),
            static_cast<int>(std::lround((p.y - 0.5 + offset.y) * (1 << kShift)))};
}

void polyline(cv::Mat3b &img, const View &v, const PolylineM &pts, bool closed,
              const cv::Scalar &col, int thick, cv::Point offset = {}) {
    if (pts.size() < 2)
        return;
    std::vector<cv::Point> p;
    p.reserve(pts.size());
    for (const PointM &q : pts)
        p.push_back(fixpt(v, q.x_m, q.y_m, offset));
    const cv::Point *pp = p.data();
    const int n = static_cast<int>(p.size());
    cv::polylines(img, &pp, &n, 1, closed, col, thick, cv::LINE_AA, kShift);
}

cv::Size text_size(const std::string &s, double scale, int thick = 1) {
    int base = 0;
    cv::Size sz = cv::getTextSize(s, kFont, scale, thick, &base);
    return {sz.width, sz.height + base};
}

// Text with its top-left corner at tl.
void put(cv::Mat3b &img, const std::string &s, cv::Point tl, double scale,
         const cv::Scalar &col = kInk, int thick = 1) {
    int base = 0;
    cv::Size sz = cv::getTextSize(s, kFont, scale, thick, &base);
    cv::putText(img, s, {tl.x, tl.y + sz.height}, kFont, scale, col, thick, cv::LINE_AA);
}

// Text rotated 90 degrees counter-clockwise (reads bottom to top), centred at c.
void put_rotated(cv::Mat3b &img, const std::string &s, cv::Point c, double scale) {
    const cv::Size sz = text_size(s, scale);
    cv::Mat3b tmp(sz.height + 2, sz.width + 2, cv::Vec3b(255, 255, 255));
    put(tmp, s, {1, 1}, scale);
    cv::Mat3b rot;
    cv::rotate(tmp, rot, cv::ROTATE_90_COUNTERCLOCKWISE);
    cv::Rect dst(c.x - rot.cols / 2, c.y - rot.rows / 2, rot.cols, rot.rows);
    cv::Rect clip = dst & cv::Rect(0, 0, img.cols, img.rows);
    if (clip.empty())
        return;
    rot(cv::Rect(clip.x - dst.x, clip.y - dst.y, clip.width, clip.height)).copyTo(img(clip));
}

std::string fmt_num(double v, double step) {
    char buf[64];
    int decimals = 0;
    if (step < 1.0)
        decimals = static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
    if (std::fabs(v) < step * 1e-6)
        v = 0.0; // no "-0"
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

double nice_floor(double raw) {
    if (!(raw > 0))
        return 1.0;
    const double e = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {5.0, 2.0, 1.0})
        if (m * e <= raw * (1 + 1e-9))
            return m * e;
    return e;
}

struct BarSpec {
    bool grey = false; // grey ramp (criterion 16) instead of viridis
    double lo = 0.5, hi = 1.0, step = 0.1;
    std::string label; // rotated, along the bar
    double mark = NAN; // a value marked across the bar (P2)
    std::string mark_label;
    bool fail_swatch = false; // red swatch "fails (16)" under the bar
};

BarSpec bar_for(Layer layer, const cov_objective_t &obj) {
    BarSpec b;
    char buf[160];
    switch (layer) {
    case Layer::Mean:
        b.label = "E[W]: mean confidence (0.5 = not seen, 1 = certain)";
        break;
    case Layer::PGe:
        b.lo = 0.0;
        b.step = 0.2;
        std::snprintf(buf, sizeof buf, "P(W >= %.3g): probability coverage >= w_thresh",
                      obj.w_thresh);
        b.label = buf;
        b.mark = obj.p2;
        b.mark_label = "P2";
        break;
    case Layer::Criterion16:
    case Layer::Grey:
        b.grey = true;
        b.label = "E[W] mean confidence (darker = higher)";
        b.fail_swatch = layer == Layer::Criterion16;
        break;
    }
    return b;
}

constexpr int kBarWidth = 16;
constexpr int kBarMargin = 112; // gap + bar + tick labels + rotated label

void draw_bar(cv::Mat3b &img, cv::Rect bar, const BarSpec &b, const cov_objective_t &obj) {
    const auto &lut = viridis_lut();
    for (int r = 0; r < bar.height; ++r) {
        const double v = b.hi - (b.hi - b.lo) * (r + 0.5) / bar.height;
        cv::Vec3b col;
        if (b.grey) {
            const std::uint8_t gv = grey_of_mean(v);
            col = cv::Vec3b(gv, gv, gv);
        } else {
            col = lut[(size_t)lut_index(v, b.lo, b.hi)];
        }
        img(cv::Rect(bar.x, bar.y + r, bar.width, 1)).setTo(cv::Scalar(col[0], col[1], col[2]));
    }
    cv::rectangle(img, cv::Rect(bar.x - 1, bar.y - 1, bar.width + 2, bar.height + 2), kInk, 1);
    int label_right = bar.x + bar.width;
    const int nt = static_cast<int>(std::lround((b.hi - b.lo) / b.step));
    for (int i = 0; i <= nt; ++i) {
        const double v = b.lo + i * b.step;
        const int y =
            bar.y + static_cast<int>(std::lround((b.hi - v) / (b.hi - b.lo) * (bar.height - 1)));
        cv::line(img, {bar.x + bar.width, y}, {bar.x + bar.width + 4, y}, kInk, 1);
        const std::string s = fmt_num(v, b.step);
        const cv::Size sz = text_size(s, kTextScale);
        put(img, s, {bar.x + bar.width + 7, y - sz.height / 2}, kTextScale);
        label_right = std::max(label_right, bar.x + bar.width + 7 + sz.width);
    }
    if (std::isfinite(b.mark) && b.mark >= b.lo && b.mark <= b.hi) {
        const int y = bar.y + static_cast<int>(
                                  std::lround((b.hi - b.mark) / (b.hi - b.lo) * (bar.height - 1)));
        cv::line(img, {bar.x - 4, y}, {bar.x + bar.width + 3, y}, cv::Scalar(0, 0, 0), 2);
        cv::line(img, {bar.x - 4, y}, {bar.x + bar.width + 3, y}, cv::Scalar(255, 255, 255), 1);
        const cv::Size sz = text_size(b.mark_label, kTextScale);
        put(img, b.mark_label, {bar.x - 6 - sz.width, y - sz.height / 2}, kTextScale);
    }
    put_rotated(img, b.label, {label_right + 12, bar.y + bar.height / 2}, kTextScale);
    if (b.fail_swatch) {
        const cv::Rect sw(bar.x, bar.y + bar.height + 10, kBarWidth, 12);
        img(sw).setTo(cv::Scalar(kFailBgr[0], kFailBgr[1], kFailBgr[2]));
        cv::rectangle(img, cv::Rect(sw.x - 1, sw.y - 1, sw.width + 2, sw.height + 2), kInk, 1);
        char buf[96];
        std::snprintf(buf, sizeof buf, "fails (16)");
        put(img, buf, {sw.x + sw.width + 5, sw.y - 1}, kTextScale);
        std::snprintf(buf, sizeof buf, "P(W>=%.3g)<%.3g", obj.w_thresh, obj.p2);
        put(img, buf, {sw.x - 2, sw.y + sw.height + 4}, kTextScale * 0.9);
    }
}

int bar_min_height(const BarSpec &b) {
    return text_size(b.label, kTextScale).width + 10;
}

struct LegendItem {
    std::string text;
    cv::Scalar col;
    int thick;
    bool outline;
};

std::vector<LegendItem> legend_items(const PanelSpec &spec, bool has_outline) {
    std::vector<LegendItem> it;
    if (!spec.legend)
        return it;
    if (has_outline)
        it.push_back({"workspace", {}, 0, true});
    if (spec.overlays) {
        const Overlays &o = *spec.overlays;
        if (!o.planned.empty())
            it.push_back({"planned tracks", kPlannedBgr, 1, false});
        if (!o.current.empty())
            it.push_back({"track just followed", kPlannedBgr, 3, false});
        if (!o.estimated.empty())
            it.push_back({"estimated path", kEstimatedBgr, 2, false});
        if (!o.truth.empty())
            it.push_back({"true path", kTrueBgr, 2, false});
    }
    return it;
}

int item_width(const LegendItem &i) {
    return 28 + text_size(i.text, kTextScale).width + 14;
}

// Legend items laid out in rows no wider than max_w (at least one item a row):
// returns each item's (x offset, row).
std::vector<cv::Point> legend_layout(const std::vector<LegendItem> &items, int max_w, int *rows,
                                     int *width) {
    std::vector<cv::Point> at;
    int x = 0, row = 0;
    *width = 0;
    for (const auto &i : items) {
        const int w = item_width(i);
        if (x > 0 && x + w > max_w) {
            x = 0;
            ++row;
        }
        at.emplace_back(x, row);
        x += w;
        *width = std::max(*width, x);
    }
    *rows = items.empty() ? 0 : row + 1;
    return at;
}
} // namespace

void draw_outline(cv::Mat3b &img, const View &view, const std::vector<PolylineM> &rings) {
    for (const PolylineM &r : rings)
        polyline(img, view, r, true, cv::Scalar(0, 0, 0), 3);
    for (const PolylineM &r : rings)
        polyline(img, view, r, true, cv::Scalar(255, 255, 255), 1);
}

void draw_overlays(cv::Mat3b &img, const View &view, const Overlays &ov) {
    // Paths get a thin dark halo so they stay visible over every map colour.
    const cv::Scalar halo(25, 25, 25);
    for (const TrackSeg &t : ov.planned)
        polyline(img, view, {t.start, t.end}, false, kPlannedBgr, 1);
    polyline(img, view, ov.estimated, false, halo, 4);
    polyline(img, view, ov.estimated, false, kEstimatedBgr, 2);
    polyline(img, view, ov.truth, false, halo, 4);
    polyline(img, view, ov.truth, false, kTrueBgr, 2);
    for (const TrackSeg &t : ov.current) {
        polyline(img, view, {t.start, t.end}, false, cv::Scalar(255, 255, 255), 6);
        polyline(img, view, {t.start, t.end}, false, kPlannedBgr, 3);
    }
}

double nice_step(double raw) {
    if (!(raw > 0))
        return 1.0;
    const double e = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * e >= raw * (1 - 1e-9))
            return m * e;
    return 10.0 * e;
}

std::string pct(double fraction) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f %%", 100.0 * fraction);
    return buf;
}

// ---- decorated panel ---------------------------------------------------------------------

Figure render_panel(const MapInput &in, const PanelSpec &spec, const View &view) {
    const BarSpec bar = bar_for(spec.layer, in.obj);
    const auto legend = legend_items(spec, !in.outline.empty());

    const int title_h = spec.title.empty() ? 0 : text_size(spec.title, kTitleScale, 1).height + 6;
    const int sub_h = spec.subtitle.empty() ? 0 : text_size(spec.subtitle, kTextScale).height + 4;
    const int top = 8 + title_h + sub_h + 6;
    const int left = spec.axes ? 66 : 10;
    const int right = spec.colorbar ? kBarMargin : 10;
    const int axes_h = spec.axes ? 40 : 6;
    const int scale_h = spec.scalebar ? 34 : 0;
    int legend_rows = 0, legend_w = 0;
    const std::vector<cv::Point> legend_at = legend_layout(
        legend, std::max(view.cols + (spec.colorbar ? 60 : 0), 200), &legend_rows, &legend_w);
    const int legend_h = 20 * legend_rows + (legend_rows ? 2 : 0);
    const int bottom = axes_h + scale_h + legend_h + 6;

    int height = top + view.rows + bottom;
    if (spec.colorbar)
        height = std::max(height, top + bar_min_height(bar) + (bar.fail_swatch ? 44 : 0) + 8);
    int width = left + view.cols + right;
    width = std::max(width, left + text_size(spec.title, kTitleScale).width + 10);
    width = std::max(width, left + text_size(spec.subtitle, kTextScale).width + 10);
    width = std::max(width, left + legend_w + 10);

    Figure fig;
    fig.image = cv::Mat3b(height, width, cv::Vec3b(255, 255, 255));
    cv::Mat3b &img = fig.image;
    Layout lay;
    lay.view = view;
    lay.map = cv::Rect(left, top, view.cols, view.rows);

    // titles
    int y = 8;
    if (!spec.title.empty()) {
        put(img, spec.title, {left, y}, kTitleScale, kInk, 1);
        y += title_h;
    }
    if (!spec.subtitle.empty())
        put(img, spec.subtitle, {left, y}, kTextScale, cv::Scalar(70, 70, 70));

    // map
    cv::Mat3b map = render_raster(in, spec.layer, view);
    draw_outline(map, view, in.outline);
    if (spec.overlays)
        draw_overlays(map, view, *spec.overlays);
    map.copyTo(img(lay.map));
    cv::rectangle(img, cv::Rect(left - 1, top - 1, view.cols + 2, view.rows + 2), kInk, 1);

    // axes: ticks in local metres
    int by = top + view.rows + 4;
    if (spec.axes) {
        const double step = nice_step(80.0 * view.m_per_px);
        for (double v = std::ceil(view.x0_m / step) * step; v <= view.x0_m + view.width_m() + 1e-9;
             v += step) {
            const int px = left + static_cast<int>(std::lround((v - view.x0_m) / view.m_per_px));
            cv::line(img, {px, top + view.rows}, {px, top + view.rows + 4}, kInk, 1);
            const std::string s = fmt_num(v, step);
            const cv::Size sz = text_size(s, kTextScale);
            put(img, s, {px - sz.width / 2, by + 3}, kTextScale);
        }
        for (double v = std::ceil(view.y0_m / step) * step; v <= view.y0_m + view.height_m() + 1e-9;
             v += step) {
            const int py =
                top + view.rows - static_cast<int>(std::lround((v - view.y0_m) / view.m_per_px));
            cv::line(img, {left - 5, py}, {left - 1, py}, kInk, 1);
            const std::string s = fmt_num(v, step);
            const cv::Size sz = text_size(s, kTextScale);
            put(img, s, {left - 8 - sz.width, py - sz.height / 2}, kTextScale);
        }
        const std::string xl = "x east (m)";
        const cv::Size xs = text_size(xl, kTextScale);
        put(img, xl, {left + view.cols / 2 - xs.width / 2, by + 19}, kTextScale);
        put_rotated(img, "y north (m)", {12, top + view.rows / 2}, kTextScale);
        by += axes_h - 4;
    }

    // scale bar (metres) and north arrow
    if (spec.scalebar) {
        const double len_m = nice_floor(std::min(0.3 * view.width_m(), 200.0 * view.m_per_px));
        const int len_px = std::max(1, static_cast<int>(std::lround(len_m / view.m_per_px)));
        const int sx = left, sy = by + 18;
        for (int i = 0; i < 4; ++i) {
            const int x0 = sx + len_px * i / 4, x1 = sx + len_px * (i + 1) / 4;
            const cv::Scalar c = (i % 2) ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 0);
            cv::rectangle(img, cv::Rect(x0, sy, std::max(1, x1 - x0), 6), c, cv::FILLED);
        }
        cv::rectangle(img, cv::Rect(sx, sy, len_px, 6), cv::Scalar(0, 0, 0), 1);
        const std::string ls = fmt_num(len_m, len_m) + " m";
        const int lw = text_size(ls, kTextScale).width;
        if (len_px >= lw + 12) {
            put(img, "0", {sx - 3, sy - 15}, kTextScale);
            put(img, ls, {sx + len_px - lw / 2, sy - 15}, kTextScale);
        } else {
            put(img, ls, {sx + len_px + 6, sy - 5}, kTextScale);
        }
        // north arrow at the right end of the map's bottom band
        const int ax = left + std::max(view.cols - 14, len_px + 60);
        cv::arrowedLine(img, {ax, sy + 8}, {ax, sy - 12}, kInk, 2, cv::LINE_AA, 0, 0.35);
        put(img, "N", {ax - 18, sy - 10}, kTextScale);
        by += scale_h;
    }

    // legend
    if (!legend.empty()) {
        for (size_t k = 0; k < legend.size(); ++k) {
            const LegendItem &it = legend[k];
            const int lx = left + legend_at[k].x;
            const int ly = by + 4 + 20 * legend_at[k].y;
            const int cy = ly + 7;
            if (it.outline) {
                cv::line(img, {lx, cy}, {lx + 22, cy}, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
                cv::line(img, {lx, cy}, {lx + 22, cy}, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
            } else {
                cv::line(img, {lx, cy}, {lx + 22, cy}, it.col, it.thick, cv::LINE_AA);
            }
            put(img, it.text, {lx + 28, ly}, kTextScale);
        }
    }

    // colour bar
    if (spec.colorbar) {
        const int bh = std::max(view.rows, bar_min_height(bar));
        lay.colorbar = cv::Rect(left + view.cols + 14, top, kBarWidth, bh);
        draw_bar(img, lay.colorbar, bar, in.obj);
    }
    fig.panels.push_back(lay);
    return fig;
}

// ---- Fig. 1 ----------------------------------------------------------------------------------

PanelStats panel_stats(const MapInput &in) {
    PanelStats s;
    if (!in.grid || !in.region)
        return s;
    s.ok = cov_criteria_eval(in.grid, in.region, &in.obj, &s.crit) == COV_OK;
    return s;
}

std::string fig1_title(const std::string &name, const PanelStats &s) {
    if (!s.ok)
        return name + ": mean confidence n/a";
    return name + ": mean confidence " + pct(s.crit.mean);
}

std::string fig1_subtitle(const PanelStats &s, const cov_objective_t &obj) {
    if (!s.ok)
        return "(16): n/a";
    char buf[128];
    std::snprintf(buf, sizeof buf, "(16): %s of cells P(W>=%.3g)>=%.3g", pct(s.crit.frac16).c_str(),
                  obj.w_thresh, obj.p2);
    return buf;
}

Figure mosaic(const std::vector<Figure> &panels, int columns, bool shared_mean_colorbar) {
    Figure out;
    if (panels.empty())
        return out;
    columns = std::max(1, std::min(columns, static_cast<int>(panels.size())));
    const int rows = (static_cast<int>(panels.size()) + columns - 1) / columns;
    std::vector<int> colw(static_cast<size_t>(columns), 0), rowh(static_cast<size_t>(rows), 0);
    for (size_t i = 0; i < panels.size(); ++i) {
        colw[i % (size_t)columns] = std::max(colw[i % (size_t)columns], panels[i].image.cols);
        rowh[i / (size_t)columns] = std::max(rowh[i / (size_t)columns], panels[i].image.rows);
    }
    int W = 0, H = 0;
    for (int w : colw)
        W += w;
    for (int h : rowh)
        H += h;
    const int barw = shared_mean_colorbar ? kBarMargin + 10 : 0;
    BarSpec bar = bar_for(Layer::Mean, cov_objective_t{0.9, 0.95, 0.95, 0.985});
    if (shared_mean_colorbar)
        H = std::max(H, bar_min_height(bar) + 40);
    out.image = cv::Mat3b(H, W + barw, cv::Vec3b(255, 255, 255));
    int y = 0;
    for (int r = 0; r < rows; ++r) {
        int x = 0;
        for (int c = 0; c < columns; ++c) {
            const size_t i = static_cast<size_t>(r * columns + c);
            if (i >= panels.size())
                break;
            const cv::Mat3b &p = panels[i].image;
            p.copyTo(out.image(cv::Rect(x, y, p.cols, p.rows)));
            for (Layout l : panels[i].panels) {
                l.map.x += x;
                l.map.y += y;
                if (!l.colorbar.empty()) {
                    l.colorbar.x += x;
                    l.colorbar.y += y;
                }
                out.panels.push_back(l);
            }
            x += colw[(size_t)c];
        }
        y += rowh[(size_t)r];
    }
    if (shared_mean_colorbar) {
        const int top = out.panels.empty() ? 20 : out.panels.front().map.y;
        int bh = std::max(
            bar_min_height(bar),
            std::min(H - top - 20, out.panels.empty() ? 300 : out.panels.front().map.height));
        bh = std::min(bh, H - top - 4);
        cv::Rect br(W + 14, top, kBarWidth, bh);
        draw_bar(out.image, br, bar, cov_objective_t{0.9, 0.95, 0.95, 0.985});
        for (Layout &l : out.panels)
            l.colorbar = br;
    }
    return out;
}

Figure render_fig1(const std::vector<NamedMap> &maps, const View &view,
                   const Overlays *first_overlays) {
    std::vector<Figure> figs;
    for (size_t i = 0; i < maps.size(); ++i) {
        PanelSpec spec;
        spec.layer = Layer::Mean;
        const PanelStats st = panel_stats(maps[i].map);
        spec.title = fig1_title(maps[i].name, st);
        spec.subtitle = fig1_subtitle(st, maps[i].map.obj);
        spec.colorbar = false;
        spec.axes = true;
        spec.scalebar = i == 0;
        spec.legend = i == 0;
        spec.overlays = i == 0 ? first_overlays : nullptr;
        figs.push_back(render_panel(maps[i].map, spec, view));
    }
    // one row; the panels share the E[W] colour bar on the right
    return mosaic(figs, static_cast<int>(figs.size()), true);
}

} // namespace cov::render
