/*
 * covtool — libcov at work on the command line.
 *
 *   covtool look  --curve PRESET|FILE.csv [--bins K] --look MU:SIGMA [...] [--levels w1,w2]
 *   covtool curve --curve PRESET|FILE.csv
 *   covtool pass  [--curve X] [--bins K] [--sigma0 M] [--sigma-growth M_PER_SQRT_S] ...
 *
 * Output is JSON on stdout (curve: CSV). Bad arguments: a message naming the
 * bad value on stderr and exit status 2. A library error: exit status 1.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "libcov/cov.h"

#define MAX_LOOKS 64
#define MAX_REPORT_LEVELS 16
#define EXIT_USAGE 2

static void usage(FILE *f) {
    fprintf(
        f,
        "usage: covtool COMMAND [options]\n"
        "\n"
        "commands:\n"
        "  look    fuse independent looks on one cell and print its coverage as JSON\n"
        "  curve   print a lateral range curve as CSV\n"
        "  pass    apply one simulated straight pass to a 200 m x 300 m map and print\n"
        "          criteria (16) and (17) as JSON (fixed point and double reference)\n"
        "\n"
        "options:\n"
        "  --curve PRESET|FILE.csv  lateral range curve: cobble-10m, sand-10m, clay-10m or\n"
        "                           a CSV with header lateral_range_m,confidence or\n"
        "                           lateral_range_m,p_detect (default cobble-10m)\n"
        "  --bins K                 histogram levels per cell, %d..%d (default %d)\n"
        "  --look MU:SIGMA          (look) one look: signed cross-track offset MU metres\n"
        "                           (starboard +), standard deviation SIGMA metres; repeat\n"
        "  --levels w1,w2,...       coverage levels to report P(W >= w) at, in (0.5, 1];\n"
        "                           they are also placed exactly among the K levels\n"
        "                           (default 0.9,0.985)\n"
        "  --sigma0 M               (pass) position std at the start of the leg, m (default 1)\n"
        "  --sigma-rate M_PER_S     (pass) std growth along the leg, m/s (default 0.1)\n"
        "  --offset M               (pass) east offset of the leg from the box centre, m\n"
        "                           (default 0)\n"
        "  --rate HZ                (pass) pose sample rate, Hz (default 10)\n"
        "  -h, --help               this help\n"
        "  --version                print the version\n",
        COV_K_MIN, COV_K_MAX, COV_K_DEFAULT);
}

static int parse_double(const char *s, double *out) {
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    if (errno != 0 || end == s || *end != '\0' || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

static int parse_list(const char *s, double *out, int cap, int *n) {
    char buf[512];
    if (strlen(s) >= sizeof buf)
        return -1;
    strcpy(buf, s);
    *n = 0;
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        if (*n >= cap || parse_double(tok, &out[*n]) != 0)
            return -1;
        (*n)++;
    }
    return *n > 0 ? 0 : -1;
}

static cov_curve_t *load_curve(const char *spec) {
    cov_curve_t *c = NULL;
    cov_status_t st = cov_curve_preset(spec, &c);
    if (st == COV_OK)
        return c;
    if (st != COV_ENOTFOUND) {
        fprintf(stderr, "covtool: curve '%s': %s\n", spec, cov_status_str(st));
        return NULL;
    }
    cov_parse_error_t err = {0, {0}};
    st = cov_curve_load_csv(spec, &c, &err);
    if (st != COV_OK) {
        if (st == COV_EIO)
            fprintf(stderr,
                    "covtool: --curve '%s' is neither a preset (cobble-10m, sand-10m, "
                    "clay-10m) nor a readable file\n",
                    spec);
        else if (err.line > 0)
            fprintf(stderr, "covtool: %s:%d: %s\n", spec, err.line, err.msg);
        else
            fprintf(stderr, "covtool: %s: %s\n", spec, err.msg[0] ? err.msg : cov_status_str(st));
        return NULL;
    }
    return c;
}

static void print_levels(const cov_levels_t *lv) {
    printf("[");
    for (int k = 0; k < lv->k; k++)
        printf("%s%.10g", k ? ", " : "", lv->w[k]);
    printf("]");
}

typedef struct {
    const char *curve;
    int bins;
    double mu[MAX_LOOKS], sigma[MAX_LOOKS];
    int n_looks;
    double report[MAX_REPORT_LEVELS];
    int n_report;
    double sigma0_m, sigma_rate_mps, offset_m, rate_hz;
} opts_t;

static int cmd_curve(const opts_t *o) {
    cov_curve_t *c = load_curve(o->curve);
    if (!c)
        return EXIT_USAGE;
    printf("# curve %s: %s, reach %.3f m, peak confidence %.6f\n", o->curve,
           cov_curve_is_signed(c) ? "signed (negative = port)" : "symmetric port/starboard",
           cov_curve_reach_m(c), cov_curve_peak(c));
    printf("lateral_range_m,confidence\n");
    for (size_t i = 0; i < cov_curve_size(c); i++) {
        double r, p;
        cov_curve_point(c, i, &r, &p); /* i < size: cannot fail */
        printf("%.6g,%.6g\n", r, p);
    }
    cov_curve_destroy(c);
    return 0;
}

static int make_levels(const opts_t *o, const cov_curve_t *c, cov_levels_t *lv) {
    /* place the reported levels and the curve's plateau confidence exactly */
    double must[MAX_REPORT_LEVELS + 1];
    int n = 0;
    for (int i = 0; i < o->n_report; i++)
        must[n++] = o->report[i];
    must[n++] = cov_curve_peak(c);
    return cov_levels_default(o->bins, must, (size_t)n, lv) == COV_OK ? 0 : -1;
}

static int cmd_look(const opts_t *o) {
    if (o->n_looks == 0) {
        fprintf(stderr, "covtool look: at least one --look MU:SIGMA is required\n");
        return EXIT_USAGE;
    }
    cov_curve_t *c = load_curve(o->curve);
    if (!c)
        return EXIT_USAGE;
    cov_levels_t lv;
    cov_lookmodel_t *lm = NULL;
    if (make_levels(o, c, &lv) != 0 || cov_lookmodel_create(c, &lv, &lm) != COV_OK) {
        fprintf(stderr, "covtool: cannot build levels for --bins %d\n", o->bins);
        cov_curve_destroy(c);
        return 1;
    }
    cov_q16_t cell[COV_K_MAX];
    cov_hist_clear(lv.k, cell);
    for (int j = 0; j < o->n_looks; j++) {
        cov_q16_t look[COV_K_MAX];
        cov_status_t st = cov_look_miss_q16(lm, o->mu[j], o->sigma[j], look);
        if (st != COV_OK) {
            fprintf(stderr, "covtool: look %d (mu %g m, sigma %g m): %s\n", j + 1, o->mu[j],
                    o->sigma[j], cov_status_str(st));
            cov_lookmodel_destroy(lm);
            cov_curve_destroy(c);
            return 1;
        }
        cov_hist_fuse(lv.k, cell, look);
    }
    printf("{\n  \"curve\": \"%s\",\n  \"bins\": %d,\n  \"levels\": ", o->curve, lv.k);
    print_levels(&lv);
    printf(",\n  \"looks\": [");
    for (int j = 0; j < o->n_looks; j++)
        printf("%s{\"mu_m\": %.10g, \"sigma_m\": %.10g}", j ? ", " : "", o->mu[j], o->sigma[j]);
    printf("],\n  \"mean\": %.10f,\n  \"mean_exact\": %.10f,\n", cov_hist_mean(&lv, cell),
           cov_ref_mean_exact(c, o->mu, o->sigma, (size_t)o->n_looks));
    printf("  \"p_ge\": {");
    for (int i = 0; i < o->n_report; i++)
        printf("%s\"%g\": %.10f", i ? ", " : "", o->report[i],
               cov_hist_p_ge(&lv, cell, o->report[i]));
    printf("},\n  \"p_ge_exact\": {");
    for (int i = 0; i < o->n_report; i++)
        printf("%s\"%g\": %.10f", i ? ", " : "", o->report[i],
               cov_ref_p_ge_exact(c, o->report[i], o->mu, o->sigma, (size_t)o->n_looks));
    printf("}\n}\n");
    cov_lookmodel_destroy(lm);
    cov_curve_destroy(c);
    return 0;
}

/* The pose samples of one straight north-going leg at x = W/2 + offset, from
 * y = 0 to H at speed_mps, position std growing linearly along it. NULL when
 * out of memory. The caller frees. */
static cov_pose_sample_t *leg_samples(const opts_t *o, double W, double H, double speed_mps,
                                      size_t *n_out) {
    const size_t n = (size_t)(H / speed_mps * o->rate_hz) + 1;
    cov_pose_sample_t *s = calloc(n, sizeof *s);
    if (!s)
        return NULL;
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / o->rate_hz;
        double sd = o->sigma0_m + o->sigma_rate_mps * t;
        s[i].utime = (int64_t)llround(t * 1e6);
        s[i].x_m = W / 2 + o->offset_m;
        s[i].y_m = speed_mps * t;
        s[i].heading_rad = 0.0;
        s[i].cov_xx_m2 = sd * sd;
        s[i].cov_yy_m2 = sd * sd;
        s[i].cov_xy_m2 = 0.0;
    }
    *n_out = n;
    return s;
}

typedef struct {
    double W, H, cell;
    int bins;
    cov_objective_t obj;
    cov_pass_stats_t ps;
    cov_criteria_t cf, cr;
} pass_result_t;

static void print_pass(const opts_t *o, const pass_result_t *r, const cov_grid_t *g) {
    printf("{\n  \"curve\": \"%s\",\n  \"bins\": %d,\n  \"workspace_m\": [%.0f, %.0f],\n"
           "  \"cell_m\": %.2f,\n  \"leg\": {\"x_m\": %.3f, \"length_m\": %.0f, \"rate_hz\": %g, "
           "\"sigma0_m\": %g, \"sigma_rate_mps\": %g},\n",
           o->curve, r->bins, r->W, r->H, r->cell, r->W / 2 + o->offset_m, r->H, o->rate_hz,
           o->sigma0_m, o->sigma_rate_mps);
    printf("  \"objective\": {\"w_thresh\": %g, \"p2\": %g, \"p1\": %g, \"w_avg\": %g},\n",
           r->obj.w_thresh, r->obj.p2, r->obj.p1, r->obj.w_avg);
    printf("  \"cells\": %zu,\n  \"cells_looked\": %zu,\n  \"tiles\": %zu,\n"
           "  \"memory_bytes\": %zu,\n",
           r->cf.cells, r->ps.cells_looked, cov_grid_tiles_allocated(g), cov_grid_memory_bytes(g));
    printf("  \"criterion16\": {\"fraction\": %.6f, \"met\": %s, \"fraction_double\": %.6f},\n",
           r->cf.frac16, r->cf.met16 ? "true" : "false", r->cr.frac16);
    printf("  \"criterion17\": {\"mean\": %.6f, \"met\": %s, \"mean_double\": %.6f}\n}\n",
           r->cf.mean, r->cf.met17 ? "true" : "false", r->cr.mean);
}

/* One straight north-going leg through a 200 m (east) x 300 m (north) box,
 * position std growing linearly along it, isotropic covariance. */
static int cmd_pass(const opts_t *o) {
    cov_curve_t *c = load_curve(o->curve);
    if (!c)
        return EXIT_USAGE;
    cov_levels_t lv;
    if (make_levels(o, c, &lv) != 0) {
        fprintf(stderr, "covtool: cannot build levels for --bins %d\n", o->bins);
        cov_curve_destroy(c);
        return 1;
    }
    pass_result_t r;
    memset(&r, 0, sizeof r);
    r.W = 200.0;
    r.H = 300.0;
    r.cell = 0.5;
    r.bins = lv.k;
    const double speed_mps = 1.5;
    cov_grid_config_t gc = {0.0,  0.0, r.cell, (int32_t)(r.W / r.cell), (int32_t)(r.H / r.cell), lv,
                            NULL, 0,   0};
    const double box[8] = {0, 0, r.W, 0, r.W, r.H, 0, r.H};
    cov_grid_t *g = NULL;
    cov_refgrid_t *ref = NULL;
    cov_lookmodel_t *lm = NULL;
    cov_workspace_t *ws = NULL;
    cov_region_t *reg = NULL;
    int rc = 1;
    if (cov_grid_create(&gc, &g) != COV_OK || cov_refgrid_create(&gc, &ref) != COV_OK ||
        cov_lookmodel_create(c, &lv, &lm) != COV_OK ||
        cov_workspace_create(box, 4, &ws) != COV_OK || cov_region_create(&gc, ws, &reg) != COV_OK) {
        fprintf(stderr, "covtool pass: cannot create the map\n");
        goto out;
    }
    size_t n = 0;
    cov_pose_sample_t *s = leg_samples(o, r.W, r.H, speed_mps, &n);
    if (!s) {
        fprintf(stderr, "covtool pass: out of memory for the leg's pose samples\n");
        goto out;
    }
    cov_pass_stats_t rs;
    cov_status_t st = cov_pass_apply(g, lm, s, n, &r.ps);
    if (st == COV_OK)
        st = cov_refgrid_pass_apply(ref, lm, s, n, &rs);
    free(s);
    if (st != COV_OK) {
        fprintf(stderr, "covtool pass: %s\n", cov_status_str(st));
        goto out;
    }
    const double wt = o->n_report > 0 ? o->report[0] : 0.9;
    const double wa = o->n_report > 1 ? o->report[1] : 0.985;
    r.obj = (cov_objective_t){wt, 0.95, 0.95, wa};
    if (cov_criteria_eval(g, reg, &r.obj, &r.cf) != COV_OK ||
        cov_refgrid_criteria(ref, reg, &r.obj, &r.cr) != COV_OK) {
        fprintf(stderr, "covtool pass: bad objective\n");
        goto out;
    }
    print_pass(o, &r, g);
    rc = 0;
out:
    cov_region_destroy(reg);
    cov_workspace_destroy(ws);
    cov_lookmodel_destroy(lm);
    cov_refgrid_destroy(ref);
    cov_grid_destroy(g);
    cov_curve_destroy(c);
    return rc;
}

/* ---- options: one table row per option, each with its setter */

/* Sets one option from its argument; 0, or EXIT_USAGE with the message printed. */
typedef int (*opt_setter_t)(opts_t *o, const char *arg);

static int set_curve(opts_t *o, const char *a) {
    o->curve = a;
    return 0;
}

static int set_bins(opts_t *o, const char *a) {
    double v;
    if (parse_double(a, &v) != 0 || v != floor(v) || v < COV_K_MIN || v > COV_K_MAX) {
        fprintf(stderr, "covtool: --bins '%s' must be an integer in %d..%d\n", a, COV_K_MIN,
                COV_K_MAX);
        return EXIT_USAGE;
    }
    o->bins = (int)v;
    return 0;
}

static int set_look(opts_t *o, const char *a) {
    const char *colon = strchr(a, ':');
    char mu_s[64];
    double mu, sg;
    if (colon && (size_t)(colon - a) < sizeof mu_s) {
        memcpy(mu_s, a, (size_t)(colon - a));
        mu_s[colon - a] = '\0';
        if (parse_double(mu_s, &mu) == 0 && parse_double(colon + 1, &sg) == 0 && sg >= 0.0) {
            if (o->n_looks >= MAX_LOOKS) {
                fprintf(stderr, "covtool: at most %d --look options\n", MAX_LOOKS);
                return EXIT_USAGE;
            }
            o->mu[o->n_looks] = mu;
            o->sigma[o->n_looks] = sg;
            o->n_looks++;
            return 0;
        }
    }
    fprintf(stderr, "covtool: --look '%s' must be MU:SIGMA in metres (finite, SIGMA >= 0)\n", a);
    return EXIT_USAGE;
}

static int set_levels(opts_t *o, const char *a) {
    int n = 0;
    double w[MAX_REPORT_LEVELS];
    if (parse_list(a, w, MAX_REPORT_LEVELS, &n) != 0) {
        fprintf(stderr,
                "covtool: --levels '%s' must be a comma-separated list of at most %d numbers\n", a,
                MAX_REPORT_LEVELS);
        return EXIT_USAGE;
    }
    for (int i = 0; i < n; i++)
        if (!(w[i] > 0.5) || w[i] > 1.0) {
            fprintf(stderr, "covtool: --levels value %g is outside (0.5, 1]\n", w[i]);
            return EXIT_USAGE;
        }
    memcpy(o->report, w, (size_t)n * sizeof w[0]);
    o->n_report = n;
    return 0;
}

/* A number for --name in [lo, hi] (lo excluded when lo_open), named with its unit. */
static int set_number(const char *name, const char *a, double lo, double hi, int lo_open,
                      double *out) {
    double v;
    if (parse_double(a, &v) != 0 || (lo_open ? !(v > lo) : !(v >= lo)) || !(v <= hi)) {
        fprintf(stderr, "covtool: bad value '%s' for --%s\n", a, name);
        return EXIT_USAGE;
    }
    *out = v;
    return 0;
}

static int set_sigma0(opts_t *o, const char *a) {
    return set_number("sigma0 (m, >= 0)", a, 0.0, INFINITY, 0, &o->sigma0_m);
}
static int set_sigma_rate(opts_t *o, const char *a) {
    return set_number("sigma-rate (m/s, >= 0)", a, 0.0, INFINITY, 0, &o->sigma_rate_mps);
}
static int set_offset(opts_t *o, const char *a) {
    return set_number("offset (m)", a, -INFINITY, INFINITY, 0, &o->offset_m);
}
static int set_rate(opts_t *o, const char *a) {
    return set_number("rate (Hz, in (0, 1000])", a, 0.0, 1000.0, 1, &o->rate_hz);
}

typedef struct {
    const char *name;
    opt_setter_t set;
} opt_row_t;

static const opt_row_t k_options[] = {
    {"curve", set_curve},   {"bins", set_bins},     {"look", set_look},
    {"levels", set_levels}, {"sigma0", set_sigma0}, {"sigma-rate", set_sigma_rate},
    {"offset", set_offset}, {"rate", set_rate},
};
#define N_OPTIONS (sizeof k_options / sizeof k_options[0])
enum { OPT_FIRST = 256, OPT_VERSION = OPT_FIRST + (int)N_OPTIONS };

/* Parses argv[2..] against k_options; -1: run the command, else the exit status. */
static int parse_options(int argc, char **argv, opts_t *o) {
    struct option longopts[N_OPTIONS + 3];
    for (size_t i = 0; i < N_OPTIONS; i++)
        longopts[i] =
            (struct option){k_options[i].name, required_argument, NULL, OPT_FIRST + (int)i};
    longopts[N_OPTIONS] = (struct option){"help", no_argument, NULL, 'h'};
    longopts[N_OPTIONS + 1] = (struct option){"version", no_argument, NULL, OPT_VERSION};
    longopts[N_OPTIONS + 2] = (struct option){NULL, 0, NULL, 0};
    optind = 2;
    int ch;
    while ((ch = getopt_long(argc, argv, "h", longopts, NULL)) != -1) {
        if (ch == 'h') {
            usage(stdout);
            return 0;
        }
        if (ch == OPT_VERSION) {
            printf("covtool %s\n", COV_VERSION_STRING);
            return 0;
        }
        if (ch < OPT_FIRST || ch >= OPT_VERSION) {
            usage(stderr);
            return EXIT_USAGE;
        }
        const int rc = k_options[ch - OPT_FIRST].set(o, optarg);
        if (rc != 0)
            return rc;
    }
    if (optind < argc) {
        fprintf(stderr, "covtool: unexpected argument '%s'\n", argv[optind]);
        return EXIT_USAGE;
    }
    return -1;
}

/* ---- commands */

typedef struct {
    const char *name;
    int (*run)(const opts_t *o);
} command_t;

static const command_t k_commands[] = {
    {"look", cmd_look}, {"curve", cmd_curve}, {"pass", cmd_pass}};

static void default_options(opts_t *o) {
    memset(o, 0, sizeof *o);
    o->curve = "cobble-10m";
    o->bins = COV_K_DEFAULT;
    o->report[0] = 0.9;
    o->report[1] = 0.985;
    o->n_report = 2;
    o->sigma0_m = 1.0;
    o->sigma_rate_mps = 0.1;
    o->rate_hz = 10.0;
}

int main(int argc, char **argv) {
    if (argc < 2) {
        usage(stderr);
        return EXIT_USAGE;
    }
    if (strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "--help") == 0) {
        usage(stdout);
        return 0;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("covtool %s\n", COV_VERSION_STRING);
        return 0;
    }
    for (size_t i = 0; i < sizeof k_commands / sizeof k_commands[0]; i++) {
        if (strcmp(argv[1], k_commands[i].name) != 0)
            continue;
        opts_t o;
        default_options(&o);
        const int rc = parse_options(argc, argv, &o);
        return rc >= 0 ? rc : k_commands[i].run(&o);
    }
    fprintf(stderr, "covtool: unknown command '%s' (want look, curve or pass)\n", argv[1]);
    return EXIT_USAGE;
}
