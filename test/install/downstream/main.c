/* Downstream check of the installed C core (cov::core, libcov.pc) and, unless
 * DOWNSTREAM_NO_IO is defined, of cov::io (libcov-io.pc): a curve preset, a
 * 100 m x 100 m grid, one north-going pass through its middle, criteria (17). */
#include <libcov/cov.h>
#ifndef DOWNSTREAM_NO_IO
#include <libcov/mapfile.h>
#endif

#include <stdio.h>
#include <stdlib.h>

int main(void) {
    cov_curve_t *c = NULL;
    if (cov_curve_preset("cobble-10m", &c) != COV_OK) {
        fprintf(stderr, "downstream: no cobble-10m preset\n");
        return 1;
    }
    const double must[1] = {0.985};
    cov_levels_t lv;
    cov_lookmodel_t *lm = NULL;
    if (cov_levels_default(COV_K_DEFAULT, must, 1, &lv) != COV_OK ||
        cov_lookmodel_create(c, &lv, &lm) != COV_OK) {
        fprintf(stderr, "downstream: cannot build the look model\n");
        return 1;
    }
    const double W = 100.0, H = 100.0, cell = 0.5;
    cov_grid_config_t gc = {0.0,  0.0, cell, (int32_t)(W / cell), (int32_t)(H / cell), lv,
                            NULL, 0,   0};
    const double box[8] = {0, 0, W, 0, W, H, 0, H};
    cov_grid_t *g = NULL;
    cov_workspace_t *ws = NULL;
    cov_region_t *reg = NULL;
    if (cov_grid_create(&gc, &g) != COV_OK || cov_workspace_create(box, 4, &ws) != COV_OK ||
        cov_region_create(&gc, ws, &reg) != COV_OK) {
        fprintf(stderr, "downstream: cannot create the grid\n");
        return 1;
    }
    enum { N = 101 };
    cov_pose_sample_t s[N];
    for (int i = 0; i < N; i++) {
        s[i].utime = (int64_t)i * 1000000;
        s[i].x_m = W / 2;
        s[i].y_m = (double)i; /* 1 m/s north */
        s[i].heading_rad = 0.0;
        s[i].cov_xx_m2 = 1.0 + 0.01 * i;
        s[i].cov_yy_m2 = 1.0 + 0.01 * i;
        s[i].cov_xy_m2 = 0.0;
    }
    cov_pass_stats_t ps;
    cov_status_t st = cov_pass_apply(g, lm, s, N, &ps);
    if (st != COV_OK) {
        fprintf(stderr, "downstream: pass: %s\n", cov_status_str(st));
        return 1;
    }
    cov_objective_t obj = {0.9, 0.95, 0.95, 0.985};
    cov_criteria_t cr;
    if (cov_criteria_eval(g, reg, &obj, &cr) != COV_OK) {
        fprintf(stderr, "downstream: criteria failed\n");
        return 1;
    }
    printf("libcov %s: cells %zu looked %zu mean %.6f\n", COV_VERSION_STRING, cr.cells,
           ps.cells_looked, cr.mean);
    int ok = ps.cells_looked > 0 && cr.mean > 0.5 && cr.mean < 1.0;
#ifndef DOWNSTREAM_NO_IO
    uint32_t crc = 0;
    if (cov_mapfile_checksum(g, &crc) != COV_OK) {
        fprintf(stderr, "downstream: checksum failed\n");
        ok = 0;
    }
    printf("map crc32 %08x\n", (unsigned)crc);
#endif
    cov_region_destroy(reg);
    cov_workspace_destroy(ws);
    cov_lookmodel_destroy(lm);
    cov_grid_destroy(g);
    cov_curve_destroy(c);
    printf("%s\n", ok ? "downstream core OK" : "downstream core FAILED");
    return ok ? 0 : 1;
}
