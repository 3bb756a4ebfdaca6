// handles.hpp — std::unique_ptr owners for libcov's C handles.
//
// C++ code holds every libcov handle in one of these, so that an early return
// or an exception cannot leak it and no translation unit defines its own deleter.
// Each deleter calls the handle's destroy function, which accepts NULL.
#pragma once

#include <memory>

extern "C" {
#include "libcov/criteria_cache.h"
#include "libcov/curve.h"
#include "libcov/grid.h"
#include "libcov/look.h"
#include "libcov/polygon.h"
#include "libcov/ref.h"
}

namespace cov {

struct CurveDeleter {
    void operator()(cov_curve_t *c) const { cov_curve_destroy(c); }
};
struct GridDeleter {
    void operator()(cov_grid_t *g) const { cov_grid_destroy(g); }
};
struct LookModelDeleter {
    void operator()(cov_lookmodel_t *l) const { cov_lookmodel_destroy(l); }
};
struct WorkspaceDeleter {
    void operator()(cov_workspace_t *w) const { cov_workspace_destroy(w); }
};
struct RegionDeleter {
    void operator()(cov_region_t *r) const { cov_region_destroy(r); }
};
struct CriteriaCacheDeleter {
    void operator()(cov_criteria_cache_t *c) const { cov_criteria_cache_destroy(c); }
};
struct RefGridDeleter {
    void operator()(cov_refgrid_t *r) const { cov_refgrid_destroy(r); }
};

using CurvePtr = std::unique_ptr<cov_curve_t, CurveDeleter>;
using GridPtr = std::unique_ptr<cov_grid_t, GridDeleter>;
using LookModelPtr = std::unique_ptr<cov_lookmodel_t, LookModelDeleter>;
using WorkspacePtr = std::unique_ptr<cov_workspace_t, WorkspaceDeleter>;
using RegionPtr = std::unique_ptr<cov_region_t, RegionDeleter>;
using CriteriaCachePtr = std::unique_ptr<cov_criteria_cache_t, CriteriaCacheDeleter>;
using RefGridPtr = std::unique_ptr<cov_refgrid_t, RefGridDeleter>;

} // namespace cov
