// map_core_create.cpp - MapCore::create: check the [map] config and build the
// parts (curves and look models, grids, workspace region).
#include "map_core.hpp"

#include <cmath>

#include "libcov/tile_zstd.h"

namespace cov {

struct MapCore::Parts {
    LookModels models{cov_levels_t{}};
    WorkspacePtr workspace;
    RegionPtr region;
    GridPtr base, live, pub;
};

MapCore::MapCore(const MapConfig &cfg, Parts &&p)
    : cfg_(cfg), models_(std::move(p.models)), workspace_(std::move(p.workspace)),
      region_(std::move(p.region)), live_(std::move(p.live)),
      tracker_(cfg.straight_tol_deg, cfg.max_turn_rate_deg_s, cfg.default_curve),
      folder_(std::move(p.base), models_),
      publisher_(std::move(p.pub), region_.get(), cfg.objective, cfg.publish_period_s, counters_),
      suffix_exact_(cfg.straight_tol_deg <= 75.0) {}

namespace {

void check_scalars(const MapConfig &cfg) {
    if (!(cfg.cell_m > 0) || !std::isfinite(cfg.cell_m))
        throw ConfigError("[map] cell_m must be > 0");
    if (!(cfg.width_m >= cfg.cell_m) || !(cfg.height_m >= cfg.cell_m) ||
        !std::isfinite(cfg.width_m) || !std::isfinite(cfg.height_m))
        throw ConfigError("[map] width_m and height_m must be at least one cell");
    if (cov_objective_check(&cfg.objective) != COV_OK)
        throw ConfigError("[map] objective out of range (w_thresh in (0.5,1], p1/p2 in [0,1], "
                          "w_avg in [0.5,1])");
    if (!(cfg.publish_period_s > 0))
        throw ConfigError("[map] publish_period_s must be > 0");
}

// The presets, then the extra curves (replacing a preset of the same name),
// and levels that place the mission thresholds and every curve's plateau
// exactly.
void load_curves(const MapConfig &cfg, const CurveSet &extra, LookModels *models) {
    for (const char *const *n = cov_curve_preset_names(); *n; ++n) {
        cov_curve_t *cv = nullptr;
        if (cov_curve_preset(*n, &cv) != COV_OK)
            throw ConfigError(std::string("cannot create the preset curve '") + *n + "'");
        models->add(*n, CurvePtr(cv));
    }
    for (const auto &kv : extra) {
        cov_curve_t *cv = nullptr;
        if (!kv.second || cov_curve_clone(kv.second, &cv) != COV_OK)
            throw ConfigError("curve '" + kv.first + "' is invalid");
        models->add(kv.first, CurvePtr(cv));
    }
    if (!models->has(cfg.default_curve))
        throw ConfigError("[map] default_curve '" + cfg.default_curve + "' is not a known curve");
    std::vector<double> must{cfg.objective.w_thresh, cfg.objective.w_avg};
    for (const auto &kv : models->curves())
        must.push_back(cov_curve_peak(kv.second.get()));
    cov_levels_t levels{};
    if (cov_levels_default(cfg.bins, must.data(), must.size(), &levels) != COV_OK)
        throw ConfigError("[map] bins must be in " + std::to_string(COV_K_MIN) + ".." +
                          std::to_string(COV_K_MAX));
    models->set_levels(levels);
}

cov_grid_config_t grid_config(const MapConfig &cfg, const cov_levels_t &levels) {
    if (cfg.width_m / cfg.cell_m > COV_GRID_MAX_CELLS_PER_SIDE ||
        cfg.height_m / cfg.cell_m > COV_GRID_MAX_CELLS_PER_SIDE)
        throw ConfigError("[map] width_m or height_m is more than " +
                          std::to_string(COV_GRID_MAX_CELLS_PER_SIDE) + " cells of cell_m");
    cov_grid_config_t gc{};
    gc.origin_x_m = cfg.origin_x_m;
    gc.origin_y_m = cfg.origin_y_m;
    gc.cell_m = cfg.cell_m;
    gc.width_cells = static_cast<int32_t>(std::ceil(cfg.width_m / cfg.cell_m - 1e-9));
    gc.height_cells = static_cast<int32_t>(std::ceil(cfg.height_m / cfg.cell_m - 1e-9));
    gc.levels = levels;
    if (cfg.cold_after_s > 0) {
        gc.cold_codec = cov_tile_codec_zstd();
        gc.cold_after_us = static_cast<int64_t>(cfg.cold_after_s * 1e6);
        gc.cold_cache_tiles = cfg.cold_cache_tiles;
    }
    const int64_t tiles = map_tiles(gc.width_cells, gc.height_cells);
    if (tiles > kMaxMapTiles)
        throw ConfigError("[map] width_m x height_m = " + std::to_string(cfg.width_m) + " m x " +
                          std::to_string(cfg.height_m) + " m at cell_m " +
                          std::to_string(cfg.cell_m) + " m is " + std::to_string(tiles) +
                          " tiles of 32 x 32 cells; at most " + std::to_string(kMaxMapTiles));
    return gc;
}

GridPtr make_grid(const cov_grid_config_t &gc) {
    cov_grid_t *g = nullptr;
    if (cov_grid_create(&gc, &g) != COV_OK)
        throw ConfigError("[map] grid geometry invalid or too large");
    return GridPtr(g);
}

// The workspace polygon (default: the whole grid) less its holes, as cells.
void make_region(const MapConfig &cfg, const cov_grid_config_t &gc, WorkspacePtr *ws_out,
                 RegionPtr *region_out) {
    std::vector<double> ws = cfg.workspace_xy_m;
    if (ws.empty()) {
        const double x0 = cfg.origin_x_m, y0 = cfg.origin_y_m;
        const double x1 = x0 + gc.width_cells * cfg.cell_m, y1 = y0 + gc.height_cells * cfg.cell_m;
        ws = {x0, y0, x1, y0, x1, y1, x0, y1};
    }
    cov_workspace_t *w = nullptr;
    if (ws.size() % 2 || cov_workspace_create(ws.data(), ws.size() / 2, &w) != COV_OK)
        throw ConfigError(
            "[map] workspace polygon invalid (needs >= 3 finite vertices, non-zero area)");
    WorkspacePtr workspace(w);
    for (size_t i = 0; i < cfg.holes_xy_m.size(); i++) {
        const auto &h = cfg.holes_xy_m[i];
        if (h.size() % 2 || cov_workspace_add_hole(w, h.data(), h.size() / 2) != COV_OK)
            throw ConfigError("[map] keep-out hole " + std::to_string(i) + " invalid");
    }
    cov_region_t *r = nullptr;
    if (cov_region_create(&gc, w, &r) != COV_OK)
        throw ConfigError("[map] workspace polygon covers no cell of the grid");
    RegionPtr region(r);
    if (cov_region_cells(r) == 0)
        throw ConfigError("[map] workspace polygon covers no cell of the grid");
    *ws_out = std::move(workspace);
    *region_out = std::move(region);
}

} // namespace

std::unique_ptr<MapCore> MapCore::create(const MapConfig &cfg, const CurveSet &extra_curves) {
    check_scalars(cfg);
    Parts p;
    load_curves(cfg, extra_curves, &p.models);
    const cov_grid_config_t gc = grid_config(cfg, p.models.levels());
    p.base = make_grid(gc);
    p.live = make_grid(gc);
    p.pub = make_grid(gc);
    make_region(cfg, gc, &p.workspace, &p.region);
    return std::unique_ptr<MapCore>(new MapCore(cfg, std::move(p)));
}

} // namespace cov
