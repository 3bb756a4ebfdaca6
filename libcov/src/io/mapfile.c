/*
 * mapfile.c — map file encode / decode / atomic save (format in mapfile.h).
 */
#define _POSIX_C_SOURCE 200809L
#include "libcov/mapfile.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

static const char k_magic[8] = {'L', 'I', 'B', 'C', 'O', 'V', 'M', 'P'};
#define FIXED_HEADER 80u /* bytes from offset 16 to the levels */

__attribute__((format(printf, 3, 4))) static void put_err(char *err, size_t errlen, const char *fmt,
                                                          ...) {
    if (!err || errlen == 0)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

/* ---- little-endian writers / readers --------------------------------------- */
static void w32(uint8_t *p, uint32_t v) {
    for (int i = 0; i < 4; i++)
        p[i] = (uint8_t)(v >> (8 * i));
}
static void w64(uint8_t *p, uint64_t v) {
    for (int i = 0; i < 8; i++)
        p[i] = (uint8_t)(v >> (8 * i));
}
static void wf64(uint8_t *p, double d) {
    uint64_t v;
    memcpy(&v, &d, sizeof v);
    w64(p, v);
}
static uint32_t r32(const uint8_t *p) {
    uint32_t v = 0;
    for (int i = 0; i < 4; i++)
        v |= (uint32_t)p[i] << (8 * i);
    return v;
}
static uint64_t r64(const uint8_t *p) {
    uint64_t v = 0;
    for (int i = 0; i < 8; i++)
        v |= (uint64_t)p[i] << (8 * i);
    return v;
}
static double rf64(const uint8_t *p) {
    uint64_t v = r64(p);
    double d;
    memcpy(&d, &v, sizeof d);
    return d;
}

static uint32_t crc_of(const uint8_t *buf, size_t len) {
    uLong c = crc32(0L, Z_NULL, 0);
    while (len > 0) { /* zlib takes uInt lengths */
        uInt chunk = len > (1u << 30) ? (1u << 30) : (uInt)len;
        c = crc32(c, buf, chunk);
        buf += chunk;
        len -= chunk;
    }
    return (uint32_t)c;
}

/* ---- encoding, streamed: header, tile records, CRC -------------------------- */

/* Where the encoding goes, in pieces: 0, or -1 to stop (errno set). */
typedef int (*emit_fn)(void *ctx, const uint8_t *b, size_t n);

static size_t encoded_bytes(const cov_grid_t *g) {
    const size_t K = (size_t)cov_grid_config(g)->levels.k;
    const size_t rec = 16u + 2u * (size_t)COV_TILE_CELLS * K;
    return 16u + FIXED_HEADER + 8u * K + cov_grid_tiles_allocated(g) * rec + 4u;
}

static size_t write_header(const cov_grid_t *g, const cov_mapfile_meta_t *meta, uint8_t *b) {
    const cov_grid_config_t *cfg = cov_grid_config(g);
    const int K = cfg->levels.k;
    const size_t header = FIXED_HEADER + 8u * (size_t)K;
    memcpy(b, k_magic, 8);
    w32(b + 8, COV_MAPFILE_VERSION);
    w32(b + 12, (uint32_t)header);
    wf64(b + 16, cfg->origin_x_m);
    wf64(b + 24, cfg->origin_y_m);
    wf64(b + 32, cfg->cell_m);
    w32(b + 40, (uint32_t)cfg->width_cells);
    w32(b + 44, (uint32_t)cfg->height_cells);
    w32(b + 48, (uint32_t)K);
    w32(b + 52, (uint32_t)cov_grid_tiles_allocated(g));
    w64(b + 56, cov_grid_generation(g));
    w64(b + 64, (uint64_t)(meta ? meta->utime : 0));
    w64(b + 72, (uint64_t)(meta ? meta->last_window_id : -1));
    wf64(b + 80, meta ? meta->origin_lat_deg : NAN);
    wf64(b + 88, meta ? meta->origin_lon_deg : NAN);
    for (int k = 0; k < K; k++)
        wf64(b + 96 + 8 * (size_t)k, cfg->levels.w[k]);
    return 16u + header;
}

/* The encoding of g through emit, one tile record at a time (so that a
 * save holds one record, not the whole file), and its CRC in *crc.
 * COV_OK; COV_ENOMEM; COV_EIO when emit stopped. */
static cov_status_t encode_to(const cov_grid_t *g, const cov_mapfile_meta_t *meta, emit_fn emit,
                              void *ctx, uint32_t *crc) {
    const size_t tile_vals = (size_t)COV_TILE_CELLS * (size_t)cov_grid_config(g)->levels.k;
    const size_t rec = 16u + 2u * tile_vals;
    uint8_t head[16u + FIXED_HEADER + 8u * COV_K_MAX];
    uint8_t *r = malloc(rec);
    if (!r)
        return COV_ENOMEM;
    const size_t hn = write_header(g, meta, head);
    uLong c = crc32(crc32(0L, Z_NULL, 0), head, (uInt)hn);
    cov_status_t st = emit(ctx, head, hn) == 0 ? COV_OK : COV_EIO;
    size_t cur = 0;
    int32_t tx, ty;
    while (st == COV_OK && cov_grid_next_tile(g, &cur, &tx, &ty)) {
        const cov_q16_t *t = cov_grid_tile_once(g, tx, ty); /* each once: no cache churn */
        w32(r, (uint32_t)tx);
        w32(r + 4, (uint32_t)ty);
        w64(r + 8, cov_grid_tile_generation(g, tx, ty));
        for (size_t i = 0; i < tile_vals; i++) {
            r[16 + 2 * i] = (uint8_t)(t[i] & 0xFFu);
            r[16 + 2 * i + 1] = (uint8_t)(t[i] >> 8);
        }
        c = crc32(c, r, (uInt)rec); /* a record is far below zlib's uInt limit */
        if (emit(ctx, r, rec) != 0)
            st = COV_EIO;
    }
    free(r);
    if (st != COV_OK)
        return st;
    uint8_t tail[4];
    w32(tail, (uint32_t)c);
    *crc = (uint32_t)c;
    return emit(ctx, tail, 4) == 0 ? COV_OK : COV_EIO;
}

typedef struct {
    uint8_t *b;
    size_t at;
} mem_sink_t;

static int emit_mem(void *ctx, const uint8_t *b, size_t n) {
    mem_sink_t *m = ctx;
    memcpy(m->b + m->at, b, n);
    m->at += n;
    return 0;
}

static int emit_none(void *ctx, const uint8_t *b, size_t n) {
    (void)ctx, (void)b, (void)n;
    return 0;
}

cov_status_t cov_mapfile_encode(const cov_grid_t *g, const cov_mapfile_meta_t *meta, uint8_t **buf,
                                size_t *len) {
    if (!g || !buf || !len)
        return COV_EINVAL;
    const size_t total = encoded_bytes(g);
    mem_sink_t m = {malloc(total), 0};
    if (!m.b)
        return COV_ENOMEM;
    uint32_t crc = 0;
    const cov_status_t st = encode_to(g, meta, emit_mem, &m, &crc);
    if (st != COV_OK) {
        free(m.b);
        return st;
    }
    *buf = m.b;
    *len = total;
    return COV_OK;
}

cov_status_t cov_mapfile_decode(const uint8_t *buf, size_t len, cov_grid_t **out,
                                cov_mapfile_meta_t *meta, char *err, size_t errlen) {
    if (!buf || !out)
        return COV_EINVAL;
    if (len < 16u + FIXED_HEADER + 4u) {
        put_err(err, errlen, "map file too short (%zu bytes)", len);
        return COV_ECORRUPT;
    }
    if (memcmp(buf, k_magic, 8) != 0) {
        put_err(err, errlen, "not a libcov map file (bad magic)");
        return COV_ECORRUPT;
    }
    uint32_t version = r32(buf + 8);
    if (version != COV_MAPFILE_VERSION) {
        put_err(err, errlen, "map file version %u, this build reads version %u", version,
                COV_MAPFILE_VERSION);
        return COV_ECORRUPT;
    }
    uint32_t stored_crc = r32(buf + len - 4);
    uint32_t crc = crc_of(buf, len - 4);
    if (crc != stored_crc) {
        put_err(err, errlen,
                "map file checksum mismatch (stored %08x, computed %08x): "
                "truncated or corrupted",
                stored_crc, crc);
        return COV_ECORRUPT;
    }
    const uint32_t header = r32(buf + 12);
    const int32_t K = (int32_t)r32(buf + 48);
    if (K < COV_K_MIN || K > COV_K_MAX) {
        put_err(err, errlen, "map file has K = %d levels (allowed %d..%d)", K, COV_K_MIN,
                COV_K_MAX);
        return COV_ECORRUPT;
    }
    if (header != FIXED_HEADER + 8u * (uint32_t)K) {
        put_err(err, errlen, "map file header size %u does not match K = %d", header, K);
        return COV_ECORRUPT;
    }
    if (len < 16u + (size_t)header + 4u) { /* the levels are read before the size check */
        put_err(err, errlen, "map file size %zu too short for its %u-byte header", len, header);
        return COV_ECORRUPT;
    }
    cov_grid_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.origin_x_m = rf64(buf + 16);
    cfg.origin_y_m = rf64(buf + 24);
    cfg.cell_m = rf64(buf + 32);
    cfg.width_cells = (int32_t)r32(buf + 40);
    cfg.height_cells = (int32_t)r32(buf + 44);
    const uint32_t n_tiles = r32(buf + 52);
    const uint64_t generation = r64(buf + 56);
    double w[COV_K_MAX];
    for (int k = 0; k < K; k++)
        w[k] = rf64(buf + 96 + 8 * (size_t)k);
    if (cov_levels_make(K, w, &cfg.levels) != COV_OK) {
        put_err(err, errlen, "map file levels are not strictly increasing in (0.5, 1] ending at 1");
        return COV_ECORRUPT;
    }
    const size_t tile_vals = (size_t)COV_TILE_CELLS * (size_t)K;
    const size_t rec = 16u + 2u * tile_vals;
    if ((len - 20u - header) / rec < n_tiles || 16u + header + (size_t)n_tiles * rec + 4u != len) {
        put_err(err, errlen, "map file size %zu does not match %u tiles of K = %d", len, n_tiles,
                K);
        return COV_ECORRUPT;
    }
    cov_grid_t *g = NULL;
    cov_status_t st = cov_grid_create(&cfg, &g);
    if (st == COV_EINVAL) {
        put_err(err, errlen, "map file grid geometry invalid (origin %g,%g m, cell %g m, %dx%d)",
                cfg.origin_x_m, cfg.origin_y_m, cfg.cell_m, cfg.width_cells, cfg.height_cells);
        return COV_ECORRUPT;
    }
    if (st != COV_OK)
        return st;
    cov_q16_t *tmp = malloc(tile_vals * sizeof *tmp);
    if (!tmp) {
        cov_grid_destroy(g);
        return COV_ENOMEM;
    }
    const uint8_t *p = buf + 16 + header;
    int64_t prev = -1;
    for (uint32_t i = 0; i < n_tiles; i++, p += rec) {
        int32_t tx = (int32_t)r32(p), ty = (int32_t)r32(p + 4);
        uint64_t stamp = r64(p + 8);
        int64_t order = (int64_t)ty * cov_grid_tiles_x(g) + tx;
        if (tx < 0 || ty < 0 || tx >= cov_grid_tiles_x(g) || ty >= cov_grid_tiles_y(g) ||
            order <= prev || stamp > generation) {
            put_err(err, errlen, "map file tile record %u (tx %d, ty %d) out of range or order", i,
                    tx, ty);
            st = COV_ECORRUPT;
            break;
        }
        prev = order;
        for (size_t v = 0; v < tile_vals; v++)
            tmp[v] = (cov_q16_t)(p[16 + 2 * v] | (p[16 + 2 * v + 1] << 8));
        st = cov_grid_tile_restore(g, tx, ty, tmp, stamp);
        if (st != COV_OK)
            break;
    }
    free(tmp);
    if (st == COV_OK)
        st = cov_grid_set_generation(g, generation); /* >= every stamp */
    if (st != COV_OK) {
        cov_grid_destroy(g);
        return st == COV_EINVAL ? COV_ECORRUPT : st;
    }
    if (meta) {
        meta->utime = (int64_t)r64(buf + 64);
        meta->last_window_id = (int64_t)r64(buf + 72);
        meta->origin_lat_deg = rf64(buf + 80);
        meta->origin_lon_deg = rf64(buf + 88);
    }
    *out = g;
    return COV_OK;
}

cov_status_t cov_mapfile_checksum(const cov_grid_t *g, uint32_t *crc) {
    if (!g || !crc)
        return COV_EINVAL;
    const cov_mapfile_meta_t meta = {0, -1, NAN, NAN};
    return encode_to(g, &meta, emit_none, NULL, crc);
}

static int write_all(int fd, const uint8_t *b, size_t n) {
    while (n > 0) {
        ssize_t w = write(fd, b, n);
        if (w < 0) {
            if (errno == EINTR)
                continue;
            return -1;
        }
        b += w;
        n -= (size_t)w;
    }
    return 0;
}

static int emit_fd(void *ctx, const uint8_t *b, size_t n) {
    return write_all(*(const int *)ctx, b, n);
}

cov_status_t cov_mapfile_save(const char *path, const cov_grid_t *g, const cov_mapfile_meta_t *meta,
                              char *err, size_t errlen) {
    if (!path || !g)
        return COV_EINVAL;
    size_t plen = strlen(path);
    char *tmp = malloc(plen + 5);
    if (!tmp)
        return COV_ENOMEM;
    memcpy(tmp, path, plen);
    memcpy(tmp + plen, ".tmp", 5);
    cov_status_t st = COV_OK;
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
        put_err(err, errlen, "cannot create %s: %s", tmp, strerror(errno));
        st = COV_EIO;
    } else {
        uint32_t crc = 0;
        st = encode_to(g, meta, emit_fd, &fd, &crc);
        if (st == COV_EIO) {
            put_err(err, errlen, "cannot write %s: %s", tmp, strerror(errno));
        } else if (st == COV_OK && fsync(fd) != 0) {
            put_err(err, errlen, "cannot fsync %s: %s", tmp, strerror(errno));
            st = COV_EIO;
        }
        if (close(fd) != 0 && st == COV_OK) {
            put_err(err, errlen, "cannot close %s: %s", tmp, strerror(errno));
            st = COV_EIO;
        }
        if (st == COV_OK && rename(tmp, path) != 0) {
            put_err(err, errlen, "cannot rename %s to %s: %s", tmp, path, strerror(errno));
            st = COV_EIO;
        }
        if (st != COV_OK)
            unlink(tmp);
    }
    if (st == COV_OK) { /* make the rename durable */
        char *dir = malloc(plen + 2);
        if (dir) {
            memcpy(dir, path, plen + 1);
            char *slash = strrchr(dir, '/');
            if (slash == dir)
                dir[1] = '\0';
            else if (slash)
                *slash = '\0';
            else
                strcpy(dir, ".");
            int dfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
            if (dfd >= 0) {
                (void)fsync(dfd);
                close(dfd);
            }
            free(dir);
        }
    }
    free(tmp);
    return st;
}

cov_status_t cov_mapfile_load(const char *path, cov_grid_t **out, cov_mapfile_meta_t *meta,
                              char *err, size_t errlen) {
    if (!path || !out)
        return COV_EINVAL;
    FILE *f = fopen(path, "rb");
    if (!f) {
        put_err(err, errlen, "cannot open map file %s: %s", path, strerror(errno));
        return COV_EIO;
    }
    size_t cap = 1u << 16, len = 0;
    uint8_t *b = malloc(cap);
    while (b) {
        size_t got = fread(b + len, 1, cap - len, f);
        len += got;
        if (len < cap)
            break;
        uint8_t *nb = realloc(b, cap * 2);
        if (!nb) {
            free(b);
            b = NULL;
            break;
        }
        b = nb;
        cap *= 2;
    }
    int ioerr = ferror(f);
    fclose(f);
    if (!b)
        return COV_ENOMEM;
    cov_status_t st;
    if (ioerr) {
        put_err(err, errlen, "cannot read map file %s", path);
        st = COV_EIO;
    } else {
        st = cov_mapfile_decode(b, len, out, meta, err, errlen);
    }
    free(b);
    return st;
}
