/*
 * status.h — status codes returned by every fallible libcov function.
 *
 * Convention: COV_OK (0) on success, a negative code on failure. A function that
 * fails leaves its outputs and every object it was given unchanged, unless its
 * documentation says otherwise.
 */
#ifndef LIBCOV_STATUS_H
#define LIBCOV_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum cov_status {
    COV_OK = 0,
    COV_EINVAL = -1,    /* an argument is NULL, non-finite or out of its documented range */
    COV_ENOMEM = -2,    /* an allocation failed */
    COV_EPARSE = -3,    /* malformed text input (the parse error says which line) */
    COV_EIO = -4,       /* a file could not be opened, read or written */
    COV_ERANGE = -5,    /* an index or coordinate outside the grid, or a capacity exceeded */
    COV_ENOTFOUND = -6, /* an unknown name (for example a curve preset) */
    COV_ECORRUPT = -7   /* stored data failed its format, version or checksum check */
} cov_status_t;

/* Short English description of a status code ("invalid argument", ...).
 * Never NULL; unknown codes give "unknown status". Thread-safe; cannot fail. */
const char *cov_status_str(cov_status_t status);

#ifdef __cplusplus
}
#endif
#endif /* LIBCOV_STATUS_H */
