/*
 * cov.h — libcov, uncertainty-aware sidescan coverage (umbrella header).
 *
 * Modules, bottom up:
 *   status.h    status codes
 *   frames.h    frames, units and time conventions
 *   curve.h     lateral range curves P(y)
 *   hist.h      levels and the fixed-point histogram format
 *   look.h      one look from an uncertain pose (eqs. 10-12, 19-21)
 *   grid.h      sparse tiled grid
 *   pass.h      one look per cell per pass along a leg
 *   polygon.h   workspace polygon and its rasterisation
 *   legs.h      survey lines clipped to the workspace, its long axis
 *   criteria.h  mission criteria (16), (17)
 *   info.h      confidence, entropy, expected entropy reduction (22-30)
 *   ref.h       double-precision reference path
 *
 * The library never prints, never exits, keeps no global state and allocates
 * only at object creation and on a tile's first touch.
 */
#ifndef LIBCOV_COV_H
#define LIBCOV_COV_H

#include "libcov/criteria.h"
#include "libcov/criteria_cache.h"
#include "libcov/curve.h"
#include "libcov/frames.h"
#include "libcov/grid.h"
#include "libcov/hist.h"
#include "libcov/info.h"
#include "libcov/legs.h"
#include "libcov/look.h"
#include "libcov/pass.h"
#include "libcov/polygon.h"
#include "libcov/ref.h"
#include "libcov/status.h"

#define COV_VERSION_STRING "0.1.0"

#endif /* LIBCOV_COV_H */
