/*
 * facet_util.h - the one public header of facetdb's util module: what every
 * other module needs and that is not mesh or shape logic.  Status codes and
 * the per-thread error message, debug assertions, the version, a monotonic
 * clock, a seeded random generator, checked (huge-page) array allocation,
 * exact number parsing and shortest round-trip formatting, the XXH64
 * content hash, base64, a CSV field reader and a thread pool.
 *
 * util/ reads no other module's header; every other module reads this one
 * (facet_engine.h includes it).
 *
 * Conventions, as everywhere in facetdb:
 *  - Functions return 0 (FCT_OK) or a negative fct_status; the message of
 *    the last error is kept per thread and read with fct_last_error().
 *  - What a function writes comes first in its parameters (out-parameters,
 *    buffers with their capacity, streams), then what it reads.
 *  - fct_x_new(&out, ...) (or a verb saying what it does: _open, _read)
 *    hands the caller an object to release with fct_x_free(x), which
 *    accepts NULL; a _get function fills what the caller gives and never
 *    allocates.
 */
#ifndef FACET_UTIL_H
#define FACET_UTIL_H

#include "facet_version.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Version ------------------------------------------------------------- */

/*
 * The version of the library, "MAJOR.MINOR.PATCH" (FCT_VERSION_STRING of
 * the build).
 *
 * Returns a constant string.
 */
const char *fct_version(void);

/* ---- Status and errors --------------------------------------------------- */

typedef enum fct_status {
    FCT_OK = 0,
    FCT_ERR_NOMEM = -1,       /* allocation failed */
    FCT_ERR_IO = -2,          /* open/read/write failed (errno in message) */
    FCT_ERR_PARSE = -3,       /* malformed file contents */
    FCT_ERR_INVALID = -4,     /* invalid argument or unusable data */
    FCT_ERR_LIMIT = -5,       /* declared size beyond what the input or limits allow */
    FCT_ERR_UNSUPPORTED = -6, /* a feature or format we do not handle */
    FCT_ERR_EMPTY = -7,       /* the input holds no faces */
    FCT_ERR_DB = -8,          /* database failure (translated at the db/ boundary) */
    FCT_ERR_INDEX = -9,       /* nearest-neighbour index failure */
    FCT_ERR_NOTFOUND = -10,   /* a looked-up item does not exist */
    FCT_ERR_BUSY = -11,       /* another process holds a lock past the timeout */
    FCT_ERR_VERSION = -12,    /* data written by a newer or incompatible version */
    FCT_ERR_MISMATCH = -13    /* stored parameters disagree with the requested ones */
} fct_status;

/*
 * The message of the last error set on this thread.
 *
 * Returns "" when none was set; the string is borrowed and valid until the
 * next facetdb call on this thread.
 */
const char *fct_last_error(void);

/*
 * Set this thread's message, so a caller can write
 * `return fct_error_set(FCT_ERR_PARSE, "%s: line %u: ...", ...)`.
 * Messages start lower-case and have no full stop.
 *
 * status  the status to return; any value.
 * fmt     printf format of the message; not NULL.
 * Returns status.
 */
int fct_error_set(int status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/*
 * Prefix this thread's message with "prefix: ", so a caller adds context
 * (a file name) to a lower error.  A message longer than the buffer (1 KiB)
 * is cut.
 *
 * status  the status to return; any value.
 * prefix  the context; NULL or "" leaves the message as it is.
 * Returns status.
 */
int fct_error_prefix(int status, const char *prefix);

/* Clear this thread's message. */
void fct_error_clear(void);

/*
 * Short name of a status ("parse error", ...).
 *
 * Returns a constant string, "unknown error" for a value that is no
 * fct_status; never NULL.
 */
const char *fct_status_name(int status);

/* ---- Debug assertions ---------------------------------------------------- */

/*
 * FCT_ASSERT(cond): in a build with FCT_DEBUG_CHECKS defined (CMake: Debug
 * builds, or -DFCT_DEBUG_CHECKS=ON) a false `cond` prints the condition,
 * file and line to stderr and aborts; otherwise it compiles to nothing and
 * `cond` is not evaluated.  For invariants the code relies on (half-edge
 * twins, region cover, closed loops), never for checks of input.
 * FCT_DEBUG_CHECKS_ON is 1 in such a build, else 0, for checks that need a
 * loop around their assertions.
 */
#ifdef FCT_DEBUG_CHECKS
#define FCT_DEBUG_CHECKS_ON 1
#define FCT_ASSERT(cond) ((cond) ? (void)0 : fct_assert_fail(#cond, __FILE__, __LINE__))
#else
#define FCT_DEBUG_CHECKS_ON 0
#define FCT_ASSERT(cond) ((void)0)
#endif

/* What a failed FCT_ASSERT calls: prints "facetdb: FILE:LINE: assertion
 * 'EXPR' failed" to stderr and aborts.  Does not return. */
void fct_assert_fail(const char *expr, const char *file, int line)
#if defined(__GNUC__)
    __attribute__((noreturn))
#endif
    ;

/* ---- Clock and random numbers -------------------------------------------- */

/* Monotonic wall clock in seconds (CLOCK_MONOTONIC), for phase timings. */
double fct_time_now(void);

/*
 * The next number of a splitmix64 sequence: small, fast and deterministic,
 * shared by the generators and samplers so that a seed gives the same
 * meshes and vectors everywhere.
 *
 * state  the generator's state, advanced; not NULL.  Any value is a seed.
 * Returns 64 random bits.
 */
static inline uint64_t fct_rand_next(uint64_t *state)
{
    uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* A uniform double in [0, 1) from fct_rand_next(state) (53 random bits). */
static inline double fct_rand_unit(uint64_t *state)
{
    return (double)(fct_rand_next(state) >> 11) * (1.0 / 9007199254740992.0);
}

/* ---- Array allocation ---------------------------------------------------- */

/*
 * malloc of n * size bytes with an overflow check.  Blocks of 2 MiB and more
 * are rounded up to whole 2 MiB pages and advised as transparent huge pages
 * before first touch (Linux), because first-touch page faults on small
 * pages cost more than the work done on big arrays; util/alloc.c says how
 * the blocks stay plain malloc blocks.  n or size 0 allocates one byte.
 *
 * Returns the block, to release with free(); NULL when out of memory or
 * when n * size overflows (FCT_ERR_NOMEM message set).
 */
void *fct_malloc_array(size_t n, size_t size);

/* fct_malloc_array, zero-filled. */
void *fct_calloc_array(size_t n, size_t size);

/*
 * Resize `old` to n * size bytes, as realloc.  Growing into a big block
 * copies into a fresh advised one (realloc would move it into pages that
 * fault as small ones).
 *
 * old  a block from these functions or malloc, or NULL.
 * Returns the block (free() it); NULL on failure with the message set, and
 * `old` then still valid and still the caller's.
 */
void *fct_realloc_array(void *old, size_t n, size_t size);

/* ---- Numbers ------------------------------------------------------------- */

/*
 * Parse one decimal floating-point token starting exactly at p (no leading
 * blanks), stopping at `end` at the latest.  Exact: correctly rounded, as
 * strtod in the C locale (a fast path for mantissas up to 2^53 with
 * |exponent| <= 22, a long double candidate checked with 128-bit integers
 * for 17- to 19-digit mantissas, strtod on a bounded copy otherwise).
 * Accepts "nan", "inf" and "infinity" in any case, signed, so that callers
 * can refuse them with a precise message.  Needs no NUL terminator.
 *
 * out  receives the value; not NULL.
 * Returns the first byte after the token, or NULL when no number starts at
 * p (*out then unspecified).  Cost: O(token length).
 */
const char *fct_parse_double(double *out, const char *p, const char *end);

/* An unsigned decimal integer at p (before end), saturating at UINT64_MAX.
 * Returns the byte after it, or NULL when no digit starts at p. */
const char *fct_parse_u64(uint64_t *out, const char *p, const char *end);

/* An optionally signed decimal integer at p (before end), saturating at
 * +-INT64_MAX.  Returns the byte after it, or NULL when there is none. */
const char *fct_parse_i64(int64_t *out, const char *p, const char *end);

/*
 * The shortest of printf's %.15g, %.16g and %.17g that reads back to d:
 * the text the ASCII writers print, so a written coordinate reads back to
 * the same double.  Much faster than snprintf + strtod: the digits come
 * from one long double product, printf only where a rounding is too close
 * to call.
 *
 * buf  receives the NUL-terminated text; at least 32 bytes.
 * Returns its length.
 */
int fct_format_double(char *buf, double d);

/* The same text by snprintf and strtod alone: the reference the tests hold
 * fct_format_double to. */
int fct_format_double_printf(char *buf, double d);

/*
 * A power of two to multiply by (exactly) so that x comes near 1: 2^-k with
 * x = f 2^k, f in [0.5, 1); with root 2, 2^-k with x = f 2^2k, the scale
 * of x's square root.  k stays within double's normal exponents, so the
 * scale is always finite (a subnormal x gets 2^1021: still exact, near
 * enough).  Computations that take fourth powers of coordinates work in
 * units of such a scale, which keeps them in range and every scale-free
 * result to the bit.
 *
 * x     positive and finite.
 * root  1 or 2.
 */
static inline double fct_pow2_scale(double x, int root)
{
    int e;
    frexp(x, &e);
    e /= root;
    e = e < -1021 ? -1021 : e > 1021 ? 1021 : e;
    return ldexp(1.0, -e);
}

/* ---- Files --------------------------------------------------------------- */

/*
 * Read a whole file into memory.  A device (/dev/zero) is refused rather
 * than read until memory runs out.
 *
 * data  receives the bytes, to release with free(); NULL on failure.
 * size  receives their count.
 * path  the file; "-" reads standard input.  Not NULL.
 * Returns 0, FCT_ERR_IO ("cannot open 'PATH': ...", "cannot read ...") or
 * FCT_ERR_NOMEM.
 */
int fct_file_read(void **data, size_t *size, const char *path);

/* ---- Hash and base64 ----------------------------------------------------- */

/*
 * XXH64 (seed 0) of data[0..size): the content hash that identifies model
 * files and the checksum of index files.  Not cryptographic.
 *
 * data  may be NULL when size is 0.
 * Cost: O(size), bound by memory bandwidth.
 */
uint64_t fct_hash64(const void *data, size_t size);

/*
 * Base64 (RFC 4648, padded) of data[0..len).
 *
 * data  may be NULL when len is 0.
 * Returns a new NUL-terminated string, to release with free(); NULL when
 * out of memory (no message set).
 */
char *fct_base64_encode(const uint8_t *data, size_t len);

/* ---- CSV fields ---------------------------------------------------------- */

/* A cursor over CSV text (RFC 4180): fields separated by commas, rows by
 * LF or CRLF, a field in double quotes may hold commas, line breaks and
 * doubled quotes.  Fill it with fct_csv_init; no allocation of its own. */
typedef struct fct_csv {
    const char *p, *end;
} fct_csv;

/* Start a cursor over data[0..size) (not copied: it must outlive the
 * cursor). */
static inline void fct_csv_init(fct_csv *c, const void *data, size_t size)
{
    c->p = (const char *)data;
    c->end = c->p + size;
}

/* Non-zero while bytes are left to read. */
static inline int fct_csv_more(const fct_csv *c) { return c->p < c->end; }

/*
 * Read the next field and move past its separator.  An unterminated quote
 * runs to the end of the data.
 *
 * eol  set to 1 when the field ended its row (a line break or the end of
 *      the data), else 0; not NULL.
 * c    the cursor; not NULL.
 * Returns the field's text, unquoted, as a new string to release with
 * free(); NULL when out of memory (no message set).
 */
char *fct_csv_field(int *eol, fct_csv *c);

/* ---- Thread pool --------------------------------------------------------- */

/*
 * A fixed set of items 0 .. n-1 worked on by a few threads, taken in order
 * of their index, and handed back to one consumer in the order they finish.
 * A bound on finished items nobody has taken yet keeps memory flat when the
 * consumer is slower than the workers.
 */
typedef struct fct_pool fct_pool;

/* The work on one item, run on a pool thread; `ctx` as given to
 * fct_pool_new.  Items run concurrently: fn must be reentrant. */
typedef void (*fct_pool_fn)(void *ctx, size_t item);

/*
 * Start `threads` threads working on items 0 .. n_items-1.  A worker waits
 * before taking another item while `max_pending` finished ones wait to be
 * taken by fct_pool_pop.  A thread that cannot be started is left out: see
 * fct_pool_threads (0 when even the thread list could not be allocated).
 *
 * out          receives the pool, to release with fct_pool_free; NULL on
 *              failure.  Not NULL.
 * threads      threads to start, >= 1.
 * max_pending  >= 1.
 * fn           not NULL; ctx is passed to it as is (may be NULL).
 * Returns 0, or FCT_ERR_NOMEM.
 */
int fct_pool_new(fct_pool **out, size_t n_items, unsigned threads, size_t max_pending,
                 fct_pool_fn fn, void *ctx);

/* Number of threads that started (0 .. the count asked). */
unsigned fct_pool_threads(const fct_pool *p);

/* What fct_pool_pop returns when no item finished in time. */
#define FCT_POOL_NONE SIZE_MAX

/*
 * The next finished item, waiting up to `timeout` seconds for one.
 *
 * Returns its index, or FCT_POOL_NONE on timeout.  Only one thread may pop.
 */
size_t fct_pool_pop(fct_pool *p, double timeout);

/*
 * Stop the pool: no item is started any more, running ones finish, the
 * threads are joined and the pool released.  Accepts NULL.  Items never
 * started are simply not run.
 */
void fct_pool_free(fct_pool *p);

#ifdef __cplusplus
}
#endif
#endif /* FACET_UTIL_H */
