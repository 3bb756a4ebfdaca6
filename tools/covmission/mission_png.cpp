// mission_png.cpp - covmission's images, drawn with covrender's library:
// fig1.png (desired / believed / estimated / actual, Fig. 1 of the paper),
// fig9.png (the map after each track, Fig. 9), mean_confidence.png,
// criterion16.png and paths.png (planned tracks, estimated and true paths).
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <string>

#include "mission.hpp"
#include "render.hpp"

namespace cov {

using namespace cov::render;

namespace {

bool png(const std::string &path, const cv::Mat &img) {
    bool ok = false;
    try {
        ok = cv::imwrite(path, img, {cv::IMWRITE_PNG_COMPRESSION, 9});
    } catch (const cv::Exception &) {
        ok = false;
    }
    if (!ok)
        std::fprintf(stderr, "covmission: cannot write %s\n", path.c_str());
    return ok;
}

PolylineM to_poly(const std::vector<std::pair<double, double>> &v, size_t n) {
    PolylineM p;
    for (size_t i = 0; i < n && i < v.size(); i++)
        p.push_back({v[i].first, v[i].second});
    return p;
}

/// The workspace's outer ring, then its keep-out holes, each closed.
std::vector<PolylineM> workspace_rings(const MissionConfig &mc) {
    std::vector<PolylineM> rings;
    auto add_ring = [&rings](const std::vector<double> &xy) {
        PolylineM r;
        for (size_t i = 0; i + 1 < xy.size(); i += 2)
            r.push_back({xy[i], xy[i + 1]});
        if (!r.empty())
            r.push_back(r.front());
        rings.push_back(r);
    };
    add_ring(mc.map.workspace_xy_m);
    for (const auto &h : mc.map.holes_xy_m)
        add_ring(h);
    return rings;
}

} // namespace

bool render_mission_pngs(const Mission &m, const MissionConfig &mc, const std::string &dir) {
    const cov_grid_t *est = m.estimated();
    if (!est)
        return false;
    const std::vector<PolylineM> rings = workspace_rings(mc);
    auto input = [&](const cov_grid_t *g) {
        MapInput in;
        in.grid = g;
        in.region = m.region();
        in.outline = rings;
        in.obj = mc.map.objective;
        return in;
    };
    Overlays ov;
    ov.estimated = to_poly(m.nav_path(), m.nav_path().size());
    ov.truth = to_poly(m.true_path(), m.true_path().size());
    for (const auto &t : m.tracks())
        ov.planned.push_back({t.id, {t.start_x_m, t.start_y_m}, {t.end_x_m, t.end_y_m}});
    bool ok = true;
    const cov_grid_config_t *gc = cov_grid_config(est);
    const View view = view_of_grid(*gc, auto_px_per_cell(*gc, 800));
    const View pview = view_of_grid(*gc, auto_px_per_cell(*gc, 360));
    {
        PanelSpec spec;
        spec.layer = Layer::Mean;
        spec.title = fig1_title("Estimated coverage", panel_stats(input(est)));
        spec.subtitle = fig1_subtitle(panel_stats(input(est)), mc.map.objective);
        spec.overlays = &ov;
        ok = png(dir + "/mean_confidence.png", render_panel(input(est), spec, view).image) && ok;
        spec.layer = Layer::Criterion16;
        spec.overlays = nullptr;
        spec.title = "Cells failing criterion (16)";
        ok = png(dir + "/criterion16.png", render_panel(input(est), spec, view).image) && ok;
        spec.layer = Layer::Grey;
        spec.overlays = &ov;
        spec.title = "Planned tracks (green), estimated path (red), true path (blue)";
        spec.subtitle.clear();
        ok = png(dir + "/paths.png", render_panel(input(est), spec, view).image) && ok;
    }
    {
        std::vector<NamedMap> maps;
        maps.push_back({"desired", input(m.desired())});
        maps.push_back({"believed", input(m.believed())});
        maps.push_back({"estimated", input(est)});
        maps.push_back({"actual", input(m.actual())});
        ok = png(dir + "/fig1.png", render_fig1(maps, pview, &ov).image) && ok;
    }
    if (!m.snapshots().empty()) {
        std::vector<Figure> panels;
        int n = 0;
        for (const auto &s : m.snapshots()) {
            ++n;
            Overlays so;
            so.truth = to_poly(m.true_path(), s.true_path_len);
            if (s.track >= 1 && static_cast<size_t>(s.track) <= m.tracks().size()) {
                const auto &t = m.tracks()[static_cast<size_t>(s.track - 1)];
                so.current.push_back({t.id, {t.start_x_m, t.start_y_m}, {t.end_x_m, t.end_y_m}});
            }
            MapInput mi = input(s.grid.get());
            PanelSpec spec;
            spec.layer = Layer::Mean;
            char t[96];
            std::snprintf(t, sizeof t, "after track %d", s.track);
            spec.title = t;
            spec.subtitle = fig1_title("E[W]", panel_stats(mi));
            spec.overlays = &so;
            spec.colorbar = false;
            spec.scalebar = n == 1;
            spec.legend = n == 1;
            panels.push_back(render_panel(mi, spec, pview));
        }
        ok = png(dir + "/fig9.png", mosaic(panels, 4, true).image) && ok;
    }
    return ok;
}

} // namespace cov
