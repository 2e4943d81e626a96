/* The nearest-neighbour index over the vectors of one kind: exact linear
 * scan for small collections, a FLANN randomized kd-tree forest (L1) for
 * large ones, saved as "<db>.<kind>.flann" = FLANN's own file followed by
 * our 80-byte trailer.  The trailer ties the file to the database (its uid
 * and generation) and to the exact vectors (count, dimension, checksum), and
 * checksums FLANN's payload, so every byte is verified before FLANN parses
 * it: flann_load_index trusts its input and can crash on garbage.
 *
 * libflann.so is loaded when the first index is opened, not linked: it is
 * C++ and brings libstdc++ and libgomp, whose symbol binding cost every
 * facetdb process 5.7 ms at start (a do-nothing C program: 3.4 ms without
 * it, 9.1 ms with it), about as much as polygonizing a 20k-triangle mesh,
 * for the commands that never search. */
#include "db_internal.h"

#include <flann/flann.h>

#include <dirent.h>
#include <dlfcn.h>
#include <errno.h>
#include <math.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#define TRAILER_SIZE 80
#define TRAILER_MAGIC "FCTFLANN"
#define TRAILER_FORMAT 1u
/* FLANN returns wrong neighbours for k > 250; answer those exactly. */
#define FLANN_MAX_K 250

struct fct_db_index {
    fct_db_vectors *v;
    fct_index_method method;
    flann_index_t fl;
    struct FLANNParameters fp;
};

void fct_index_opts_default(fct_index_opts *o)
{
    o->method = FCT_INDEX_AUTO;
    o->exact_below = 2000;
    o->trees = 8;
    o->checks = 256;
    o->save = 1;
}

#if defined(__GNUC__)
/* Four-lane float vectors (SSE2 on x86-64, NEON on arm64), two accumulators:
 * ~4x faster than the scalar loop.  The absolute value clears the sign bit.
 * Every 64 components the partial sum is compared with `bound` and the scan
 * of this row stops once it exceeds it: rows far from the query (other
 * classes) cost a fraction of a full distance.  The exact distance is
 * returned whenever it is <= bound. */
typedef float v4f __attribute__((vector_size(16)));
typedef uint32_t v4u __attribute__((vector_size(16)));

static float l1_bounded(const float *a, const float *b, uint32_t dim, float bound)
{
    const v4u mask = {0x7fffffffu, 0x7fffffffu, 0x7fffffffu, 0x7fffffffu};
    v4f s0 = {0, 0, 0, 0}, s1 = {0, 0, 0, 0};
    uint32_t i = 0;
    while (i + 8 <= dim) {
        uint32_t stop = i + 64 <= dim ? i + 64 : dim - (dim - i) % 8;
        for (; i < stop; i += 8) {
            v4f x0, y0, x1, y1;
            memcpy(&x0, a + i, sizeof x0);
            memcpy(&y0, b + i, sizeof y0);
            memcpy(&x1, a + i + 4, sizeof x1);
            memcpy(&y1, b + i + 4, sizeof y1);
            s0 += (v4f)((v4u)(x0 - y0) & mask);
            s1 += (v4f)((v4u)(x1 - y1) & mask);
        }
        v4f s = s0 + s1;
        if ((s[0] + s[1]) + (s[2] + s[3]) > bound) return (s[0] + s[1]) + (s[2] + s[3]);
    }
    v4f s = s0 + s1;
    float t = (s[0] + s[1]) + (s[2] + s[3]);
    for (; i < dim; i++) t += fabsf(a[i] - b[i]);
    return t;
}
#else
static float l1_bounded(const float *a, const float *b, uint32_t dim, float bound)
{
    float t = 0;
    for (uint32_t i = 0; i < dim; i++) {
        t += fabsf(a[i] - b[i]);
        if ((i & 63) == 63 && t > bound) return t;
    }
    return t;
}
#endif

/* L1 distance of two float vectors (the metric every kind uses). */
static float l1_dist(const float *a, const float *b, uint32_t dim)
{
    return l1_bounded(a, b, dim, INFINITY);
}

#ifndef FCT_FLANN_SONAME
#define FCT_FLANN_SONAME "libflann.so.1.9"
#endif

/* The FLANN entry points used here, typed from flann.h. */
static struct {
    int ok;
    char why[300];
    __typeof__(&flann_set_distance_type) set_distance_type;
    __typeof__(&flann_build_index) build_index;
    __typeof__(&flann_save_index) save_index;
    __typeof__(&flann_load_index) load_index;
    __typeof__(&flann_free_index) free_index;
    __typeof__(&flann_find_nearest_neighbors_index) find_nn_index;
    const struct FLANNParameters *defaults;
} fl;

static pthread_once_t flann_once = PTHREAD_ONCE_INIT;
static const char *flann_name;

/* FACETDB_FLANN names another FLANN build (a path or a SONAME). */
static void flann_init(void)
{
    const char *env = getenv("FACETDB_FLANN");
    flann_name = env && *env ? env : FCT_FLANN_SONAME;
    void *h = dlopen(flann_name, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        const char *e = dlerror();
        snprintf(fl.why, sizeof fl.why, "%s", e ? e : "not found");
        return;
    }
    /* dlsym returns data and functions alike as void *; POSIX makes the
     * conversion to a function pointer valid, ISO C does not mention it. */
#define SYM(field, name)                                                                       \
    do {                                                                                       \
        void *s_ = dlsym(h, name);                                                             \
        if (!s_) {                                                                             \
            snprintf(fl.why, sizeof fl.why, "symbol %s missing", name);                       \
            return;                                                                            \
        }                                                                                      \
        memcpy(&fl.field, &s_, sizeof s_);                                                     \
    } while (0)
    SYM(set_distance_type, "flann_set_distance_type");
    SYM(build_index, "flann_build_index");
    SYM(save_index, "flann_save_index");
    SYM(load_index, "flann_load_index");
    SYM(free_index, "flann_free_index");
    SYM(find_nn_index, "flann_find_nearest_neighbors_index");
    SYM(defaults, "DEFAULT_FLANN_PARAMETERS");
#undef SYM
    /* Global to the process: set once, before any index exists. */
    fl.set_distance_type(FLANN_DIST_MANHATTAN, 0);
    fl.ok = 1; /* the handle stays open for the process */
}

/* Load FLANN once; 0, or the error naming the library. */
static int flann_ready(void)
{
    pthread_once(&flann_once, flann_init);
    if (fl.ok) return 0;
    return fct_error_set(FCT_ERR_INDEX,
                         "cannot load FLANN ('%s': %s): install the Debian package 'libflann1.9'",
                         flann_name, fl.why);
}

int fct_db_index_file(char *buf, size_t cap, const char *db_path, fct_desc_kind kind)
{
    const char *name = fct_desc_kind_name(kind);
    if (!name) return fct_error_set(FCT_ERR_INVALID, "unknown descriptor kind %d", (int)kind);
    if (!db_path || !*db_path) return fct_error_set(FCT_ERR_INVALID, "no database path given");
    int n = snprintf(buf, cap, "%s.%s.flann", db_path, name);
    if (n < 0 || (size_t)n >= cap) return fct_error_set(FCT_ERR_LIMIT, "path too long");
    return 0;
}

/* ---- trailer ----------------------------------------------------------- */

typedef struct trailer {
    uint32_t format, kind;
    uint64_t uid;
    int64_t generation;
    uint64_t n;
    uint32_t dim, trees;
    uint64_t data_hash, payload_size, payload_hash;
} trailer;

static void put64(unsigned char *p, uint64_t v)
{
    for (int i = 0; i < 8; i++) p[i] = (unsigned char)(v >> (8 * i));
}
static void put32(unsigned char *p, uint32_t v)
{
    for (int i = 0; i < 4; i++) p[i] = (unsigned char)(v >> (8 * i));
}
static uint64_t get64(const unsigned char *p)
{
    uint64_t v = 0;
    for (int i = 7; i >= 0; i--) v = v << 8 | p[i];
    return v;
}
static uint32_t get32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void trailer_encode(unsigned char b[TRAILER_SIZE], const trailer *t)
{
    memcpy(b, TRAILER_MAGIC, 8);
    put32(b + 8, t->format);
    put32(b + 12, t->kind);
    put64(b + 16, t->uid);
    put64(b + 24, (uint64_t)t->generation);
    put64(b + 32, t->n);
    put32(b + 40, t->dim);
    put32(b + 44, t->trees);
    put64(b + 48, t->data_hash);
    put64(b + 56, t->payload_size);
    put64(b + 64, t->payload_hash);
    put64(b + 72, fct_hash64(b, 72));
}

static int trailer_decode(trailer *t, const unsigned char b[TRAILER_SIZE])
{
    if (memcmp(b, TRAILER_MAGIC, 8) || get64(b + 72) != fct_hash64(b, 72)) return -1;
    t->format = get32(b + 8);
    t->kind = get32(b + 12);
    t->uid = get64(b + 16);
    t->generation = (int64_t)get64(b + 24);
    t->n = get64(b + 32);
    t->dim = get32(b + 40);
    t->trees = get32(b + 44);
    t->data_hash = get64(b + 48);
    t->payload_size = get64(b + 56);
    t->payload_hash = get64(b + 64);
    return 0;
}

static uint64_t vectors_hash(const fct_db_vectors *v)
{
    uint64_t a = fct_hash64(v->data, v->n * v->dim * sizeof(float));
    uint64_t b = fct_hash64(v->ids, v->n * sizeof *v->ids);
    return a ^ (b << 1 | b >> 63);
}

/* ---- build, save, load ------------------------------------------------- */

static void params_init(struct FLANNParameters *fp, const fct_index_opts *o)
{
    *fp = *fl.defaults;
    fp->algorithm = FLANN_INDEX_KDTREE;
    fp->trees = (int)o->trees;
    fp->checks = o->checks;
    /* Seeds FLANN's rand() (split dimensions), but not the forest: Debian's
     * FLANN 1.9.2 shuffles the points of each tree with std::random_device
     * (kdtree_index.h), so two builds of one index differ slightly
     * (docs/database.md, "Determinism"). */
    fp->random_seed = 20070101;
    fp->log_level = FLANN_LOG_NONE;
    fp->cores = 1;
}

static int build(fct_db_index *ix)
{
    float speedup = 0;
    ix->fl = fl.build_index(ix->v->data, (int)ix->v->n, (int)ix->v->dim, &speedup, &ix->fp);
    if (!ix->fl)
        return fct_error_set(FCT_ERR_INDEX, "cannot build the nearest-neighbour index of %zu "
                                            "vectors", ix->v->n);
    return 0;
}

/* Hash a whole file region through mmap (0 on failure, *ok cleared). */
static uint64_t hash_fd(int fd, uint64_t size, int *ok)
{
    *ok = 0;
    if (size == 0) {
        *ok = 1;
        return fct_hash64("", 0);
    }
    void *p = mmap(NULL, (size_t)size, PROT_READ, MAP_PRIVATE, fd, 0);
    if (p == MAP_FAILED) return 0;
    uint64_t h = fct_hash64(p, (size_t)size);
    munmap(p, (size_t)size);
    *ok = 1;
    return h;
}

/* Write FLANN's file to a temporary name, append the trailer, fsync and
 * rename over the final name: readers see the old file or the new one. */
/* The folder of `file` into dir: "." for a bare name, "/" for one at the
 * root. */
static void file_dir(const char *file, char *dir, size_t cap)
{
    const char *slash = strrchr(file, '/');
    if (!slash)
        snprintf(dir, cap, ".");
    else
        snprintf(dir, cap, "%.*s", (int)(slash - file + (slash == file)), file);
}

/* Remove "<file>.tmp.<pid>" left by processes killed while saving (each
 * as large as the index) whose pid no longer runs.  A pid reused since is
 * taken as running: the file stays, never a live writer's.  One directory
 * scan per save, which rebuilds the whole forest anyway. */
static void sweep_dead_tmp(const char *file)
{
    const char *slash = strrchr(file, '/');
    const char *base = slash ? slash + 1 : file;
    char dir[4200];
    file_dir(file, dir, sizeof dir);
    size_t nb = strlen(base);
    DIR *d = opendir(dir);
    if (!d) return;
    struct dirent *e;
    while ((e = readdir(d))) {
        const char *n = e->d_name;
        if (strncmp(n, base, nb) || strncmp(n + nb, ".tmp.", 5)) continue;
        char *end;
        errno = 0;
        long pid = strtol(n + nb + 5, &end, 10);
        if (*end || errno || pid <= 0 || pid == (long)getpid()) continue;
        if (kill((pid_t)pid, 0) == 0 || errno != ESRCH) continue;
        char path[4600];
        snprintf(path, sizeof path, "%s/%s", dir, n);
        unlink(path);
    }
    closedir(d);
}

static int save(fct_db_index *ix, fct_db *db, const char *file)
{
    sweep_dead_tmp(file);
    char tmp[4400];
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", file, (long)getpid());
    int st = 0, fd = -1;
    if (fl.save_index(ix->fl, tmp) != 0) {
        st = fct_error_set(FCT_ERR_INDEX, "cannot write index file '%s'", tmp);
        goto done;
    }
    fd = open(tmp, O_RDWR);
    struct stat sb;
    if (fd < 0 || fstat(fd, &sb) != 0) {
        st = fct_error_set(FCT_ERR_IO, "cannot reopen '%s': %s", tmp, strerror(errno));
        goto done;
    }
    int ok;
    trailer t = {TRAILER_FORMAT, (uint32_t)ix->v->kind, db->uid, ix->v->generation, ix->v->n,
                 ix->v->dim, (uint32_t)ix->fp.trees, vectors_hash(ix->v),
                 (uint64_t)sb.st_size, hash_fd(fd, (uint64_t)sb.st_size, &ok)};
    unsigned char b[TRAILER_SIZE];
    trailer_encode(b, &t);
    if (!ok || pwrite(fd, b, TRAILER_SIZE, sb.st_size) != TRAILER_SIZE || fsync(fd) != 0) {
        st = fct_error_set(FCT_ERR_IO, "cannot write index file '%s': %s", tmp, strerror(errno));
        goto done;
    }
    close(fd);
    fd = -1;
    if (rename(tmp, file) != 0)
        st = fct_error_set(FCT_ERR_IO, "cannot rename '%s' to '%s': %s", tmp, file,
                           strerror(errno));
done:
    if (fd >= 0) close(fd);
    if (st) unlink(tmp);
    return st;
}

/* Check the trailer of the open file fd against `want` (format, kind, uid,
 * generation, count, dimension) and its payload against the trailer's size
 * and checksum.  0 when all match; else 1 with the reason in why, or 2 when
 * the trailer is sound but describes another state of this database (stale;
 * its payload is then not read). */
static int trailer_check(trailer *t, int fd, const trailer *want, char *why, size_t cap)
{
    struct stat sb;
    unsigned char b[TRAILER_SIZE];
    int ok;
    if (fstat(fd, &sb) != 0 || sb.st_size < TRAILER_SIZE ||
        pread(fd, b, TRAILER_SIZE, sb.st_size - TRAILER_SIZE) != TRAILER_SIZE ||
        trailer_decode(t, b) != 0) {
        snprintf(why, cap, "has no valid trailer (truncated or corrupt)");
        return 1;
    }
    if (t->format != want->format) {
        snprintf(why, cap, "has format %u, not %u", t->format, want->format);
        return 1;
    }
    if (t->uid != want->uid) {
        snprintf(why, cap, "belongs to another database");
        return 1;
    }
    if (t->kind != want->kind) { /* a copy or rename, never out of date */
        const char *k = fct_desc_kind_name((fct_desc_kind)t->kind);
        snprintf(why, cap, "is the index of kind %s, not %s", k ? k : "unknown",
                 fct_desc_kind_name((fct_desc_kind)want->kind));
        return 1;
    }
    if (t->payload_size + TRAILER_SIZE != (uint64_t)sb.st_size) {
        snprintf(why, cap, "has the wrong size (truncated or extended)");
        return 1;
    }
    /* Stale before the checksum: a file of another state is rebuilt
     * whatever its bytes hold, so reading it all to say so is waste. */
    if (t->generation != want->generation || t->n != want->n || t->dim != want->dim) {
        snprintf(why, cap, "is stale (generation %lld, %llu vectors; the database is at %lld, "
                           "%llu vectors)",
                 (long long)t->generation, (unsigned long long)t->n,
                 (long long)want->generation, (unsigned long long)want->n);
        return 2;
    }
    if (hash_fd(fd, t->payload_size, &ok) != t->payload_hash || !ok) {
        snprintf(why, cap, "is corrupt (checksum mismatch)");
        return 1;
    }
    return 0;
}

/* Verify the file against the vectors and load it.  Returns 0 when loaded;
 * otherwise 1 with the reason in why. */
static int try_load(fct_db_index *ix, fct_db *db, const char *file, char *why, size_t cap)
{
    int fd = open(file, O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        snprintf(why, cap, "%s", errno == ENOENT ? "is missing" : strerror(errno));
        return 1;
    }
    int r = 1;
    trailer t, want = {TRAILER_FORMAT, (uint32_t)ix->v->kind, db->uid, ix->v->generation,
                       ix->v->n, ix->v->dim, 0, 0, 0, 0};
    if (trailer_check(&t, fd, &want, why, cap)) goto done;
    if (t.trees != (uint32_t)ix->fp.trees) {
        snprintf(why, cap, "has %u trees, %d wanted", t.trees, ix->fp.trees);
        goto done;
    }
    if (t.data_hash != vectors_hash(ix->v)) {
        snprintf(why, cap, "was built from other vectors");
        goto done;
    }
    /* Load the very file just verified, even if it is renamed over now. */
    char fdpath[64];
    snprintf(fdpath, sizeof fdpath, "/proc/self/fd/%d", fd);
    ix->fl = fl.load_index(access(fdpath, R_OK) == 0 ? fdpath : (char *)file, ix->v->data,
                              (int)ix->v->n, (int)ix->v->dim);
    if (!ix->fl) {
        snprintf(why, cap, "could not be read by FLANN");
        goto done;
    }
    r = 0;
done:
    close(fd);
    return r;
}

int fct_db_index_file_state(fct_db *db, fct_desc_kind kind, fct_index_file_state *state,
                            char *why, size_t cap)
{
    char file[4200], buf[256];
    *state = FCT_INDEX_FILE_MISSING;
    if (!why || !cap) why = buf, cap = sizeof buf;
    why[0] = '\0';
    int st = fct_db_index_file(file, sizeof file, db->path, kind);
    if (st) return st;
    trailer t, want = {TRAILER_FORMAT, (uint32_t)kind, db->uid, 0, 0, 0, 0, 0, 0, 0};
    fct_desc_params p;
    int64_t n = 0;
    if ((st = fct_db_params_get(db, &p)) == 0)
        want.dim = fct_desc_dim(kind, &p);
    else if (st != FCT_ERR_NOTFOUND) /* nothing indexed yet: no vectors */
        return st;
    if ((st = fct_db_generation(db, &want.generation)) ||
        (st = fcti_vectors_count(db, kind, &n)))
        return st;
    want.n = (uint64_t)n;
    int fd = open(file, O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        if (errno == ENOENT) return 0;
        snprintf(why, cap, "cannot be read: %s", strerror(errno));
        *state = FCT_INDEX_FILE_BAD;
        return 0;
    }
    int r = trailer_check(&t, fd, &want, why, cap);
    close(fd);
    *state = r == 0 ? FCT_INDEX_FILE_CURRENT : r == 2 ? FCT_INDEX_FILE_STALE : FCT_INDEX_FILE_BAD;
    return 0;
}

static int dir_writable(const char *file)
{
    char dir[4200];
    file_dir(file, dir, sizeof dir);
    return access(dir, W_OK) == 0;
}

int fct_db_index_open(fct_db_index **out, fct_db *db, fct_desc_kind kind,
                      const fct_index_opts *opts, char *notice, size_t notice_cap)
{
    *out = NULL;
    if (notice && notice_cap) notice[0] = '\0';
    fct_index_opts o;
    if (opts)
        o = *opts;
    else
        fct_index_opts_default(&o);
    fct_db_index *ix = calloc(1, sizeof *ix);
    if (!ix) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    int st = fct_db_vectors_load(&ix->v, db, kind);
    if (st) goto done;
    ix->method = o.method;
    if (ix->method == FCT_INDEX_AUTO)
        ix->method = ix->v->n < o.exact_below ? FCT_INDEX_EXACT : FCT_INDEX_KDTREE;
    if (ix->v->n < 2 || ix->v->dim == 0) ix->method = FCT_INDEX_EXACT;
    if (ix->method == FCT_INDEX_EXACT) goto done; /* no FLANN needed */
    if ((st = flann_ready())) goto done;
    params_init(&ix->fp, &o);
    char file[4200], why[256];
    if ((st = fct_db_index_file(file, sizeof file, db->path, kind))) goto done;
    if (try_load(ix, db, file, why, sizeof why) == 0) goto done;
    if ((st = build(ix))) goto done;
    int saved = 0;
    if (o.save && dir_writable(file)) {
        if (save(ix, db, file) == 0)
            saved = 1;
        else
            snprintf(why + strlen(why), sizeof why - strlen(why), " (%s)", fct_last_error());
    }
    if (notice && notice_cap)
        snprintf(notice, notice_cap, "index file '%s' %s: %s", file, why,
                 saved ? "rebuilt" : "rebuilt in memory");
done:
    if (st) {
        fct_db_index_free(ix);
        return st;
    }
    *out = ix;
    return 0;
}

void fct_db_index_free(fct_db_index *ix)
{
    if (!ix) return;
    if (ix->fl) fl.free_index(ix->fl, &ix->fp);
    fct_db_vectors_free(ix->v);
    free(ix);
}

const fct_db_vectors *fct_db_index_vectors(const fct_db_index *ix) { return ix->v; }

fct_index_method fct_db_index_method(const fct_db_index *ix) { return ix->method; }

/* (distance, id) order: nearest first, ties by model id. */
static int hit_less(const fct_db_hit *a, const fct_db_hit *b)
{
    return a->distance < b->distance || (a->distance == b->distance && a->id < b->id);
}

static void insert_hit(fct_db_hit *hits, uint32_t *n, uint32_t k, fct_db_hit h)
{
    if (*n == k && !hit_less(&h, &hits[k - 1])) return;
    uint32_t i = *n < k ? (*n)++ : k - 1;
    while (i > 0 && hit_less(&h, &hits[i - 1])) {
        hits[i] = hits[i - 1];
        i--;
    }
    hits[i] = h;
}

/* The exact answer: every row, in id order. */
static uint32_t scan_exact(const fct_db_vectors *v, const float *q, uint32_t k, fct_db_hit *hits)
{
    uint32_t n = 0;
    for (size_t r = 0; r < v->n; r++) {
        /* The partial sum only grows, so a row whose partial sum passes
         * the k-th best so far cannot enter the list (ties included:
         * an equal distance with a larger id would not either, as
         * rows come in id order). */
        float bound = n == k ? hits[k - 1].distance : INFINITY;
        float d = l1_bounded(q, v->data + r * v->dim, v->dim, bound);
        if (d > bound) continue;
        fct_db_hit h = {v->ids[r], r, d};
        insert_hit(hits, &n, k, h);
    }
    return n;
}

int fct_db_index_search_ex(const fct_db_index *ix, const float *q, uint32_t k, int exact,
                           fct_db_hit *hits, fct_index_method *used)
{
    const fct_db_vectors *v = ix->v;
    if (used) *used = FCT_INDEX_EXACT;
    if (k > v->n) k = (uint32_t)v->n;
    if (k == 0) return 0;
    if (exact || ix->method != FCT_INDEX_KDTREE || !ix->fl || k > FLANN_MAX_K)
        return (int)scan_exact(v, q, k, hits);
    int idx[FLANN_MAX_K];
    float dist[FLANN_MAX_K];
    /* FLANN may find fewer than k: its search heap holds as many branches
     * as there are vectors, so a small forest drops branches.  Its C API
     * then fills the unfound index slots from an uninitialised buffer of
     * its own (NNIndex::knnSearch's size_t copy; valgrind: "depends on
     * uninitialised value"), which were read as answers: a model twice,
     * another missing.  The distances are written for found neighbours
     * only, so a slot whose distance keeps our mark (L1 is never negative)
     * was not found, and its index is never looked at. */
    for (uint32_t i = 0; i < k; i++) dist[i] = -1.0f;
    struct FLANNParameters fp = ix->fp;
    if (fl.find_nn_index(ix->fl, (float *)q, 1, idx, dist, (int)k, &fp) != 0)
        return fct_error_set(FCT_ERR_INDEX, "nearest-neighbour search failed");
    /* Recompute the distances ourselves so exact and approximate answers
     * agree to the bit, and order them by (distance, id). */
    uint32_t n = 0;
    for (uint32_t i = 0; i < k; i++) {
        if (!(dist[i] >= 0.0f) || idx[i] < 0 || (size_t)idx[i] >= v->n) continue;
        size_t r = (size_t)idx[i];
        int seen = 0;
        for (uint32_t j = 0; j < n && !seen; j++) seen = hits[j].row == r;
        if (seen) continue;
        fct_db_hit h = {v->ids[r], r, l1_dist(q, v->data + r * v->dim, v->dim)};
        insert_hit(hits, &n, k, h);
    }
    /* Short of k distinct models: asking FLANN again would drop the same
     * branches, the scan cannot miss one. */
    if (n < k) return (int)scan_exact(v, q, k, hits);
    if (used) *used = FCT_INDEX_KDTREE;
    return (int)n;
}

int fct_db_index_search(const fct_db_index *ix, const float *q, uint32_t k, int exact,
                        fct_db_hit *hits)
{
    return fct_db_index_search_ex(ix, q, k, exact, hits, NULL);
}
