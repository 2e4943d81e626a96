/* The nearest-neighbour index over the vectors of one kind: exact linear
 * scan for small collections, a FLANN randomized kd-tree forest (L1) for
 * large ones, kept in a file beside the database (db_index_file.c) and
 * checked against it on open. */
#include "db_index_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* FLANN returns wrong neighbours for k > 250; answer those exactly. */
#define FLANN_MAX_K 250

void fct_db_index_opts_default(fct_db_index_opts *o)
{
    o->method = FCT_DB_METHOD_AUTO;
    o->exact_below = 2000;
    o->trees = 8;
    o->checks = 256;
    o->save = 1;
}

#if defined(__GNUC__)
/* Four-lane float vectors (SSE2 on x86-64, NEON on arm64), two accumulators,
 * for the scan's inner loop.  The absolute value clears the sign bit.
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

/* ---- build and open ------------------------------------------------------ */

static void params_init(struct FLANNParameters *fp, const fct_db_index_opts *o)
{
    *fp = *fcti_fl.defaults;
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
    ix->fl = fcti_fl.build_index(ix->v->data, (int)ix->v->n, (int)ix->v->dim, &speedup, &ix->fp);
    if (!ix->fl)
        return fct_error_set(FCT_ERR_INDEX,
                             "cannot build the nearest-neighbour index of %zu "
                             "vectors",
                             ix->v->n);
    return 0;
}

int fct_db_index_open(fct_db_index **out, char *notice, size_t notice_cap, fct_db *db,
                      fct_desc_kind kind, const fct_db_index_opts *opts)
{
    *out = NULL;
    if (notice && notice_cap) notice[0] = '\0';
    fct_db_index_opts o;
    if (opts) o = *opts;
    else fct_db_index_opts_default(&o);
    fct_db_index *ix = calloc(1, sizeof *ix);
    if (!ix) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    int st = fct_db_vectors_new(&ix->v, db, kind);
    if (st) goto done;
    ix->method = o.method;
    if (ix->method == FCT_DB_METHOD_AUTO)
        ix->method = ix->v->n < o.exact_below ? FCT_DB_METHOD_EXACT : FCT_DB_METHOD_KDTREE;
    if (ix->v->n < 2 || ix->v->dim == 0) ix->method = FCT_DB_METHOD_EXACT;
    if (ix->method == FCT_DB_METHOD_EXACT) goto done; /* no FLANN needed */
    if ((st = fcti_flann_ready())) goto done;
    params_init(&ix->fp, &o);
    char file[4200], why[256];
    if ((st = fct_db_index_file(file, sizeof file, db->path, kind))) goto done;
    if (fcti_index_file_load(ix, db, file, why, sizeof why) == 0) goto done;
    if ((st = build(ix))) goto done;
    int saved = 0;
    if (o.save && fcti_index_dir_writable(file)) {
        if (fcti_index_file_save(ix, db, file) == 0) saved = 1;
        else snprintf(why + strlen(why), sizeof why - strlen(why), " (%s)", fct_last_error());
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
    if (ix->fl) fcti_fl.free_index(ix->fl, &ix->fp);
    fct_db_vectors_free(ix->v);
    free(ix);
}

const fct_db_vectors *fct_db_index_vectors(const fct_db_index *ix) { return ix->v; }

fct_db_method fct_db_index_method(const fct_db_index *ix) { return ix->method; }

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

int fct_db_index_search(fct_db_hit *hits, fct_db_method *used, const fct_db_index *ix,
                        const float *q, uint32_t k, int exact)
{
    const fct_db_vectors *v = ix->v;
    if (used) *used = FCT_DB_METHOD_EXACT;
    if (k > v->n) k = (uint32_t)v->n;
    if (k == 0) return 0;
    if (exact || ix->method != FCT_DB_METHOD_KDTREE || !ix->fl || k > FLANN_MAX_K)
        return (int)scan_exact(v, q, k, hits);
    int idx[FLANN_MAX_K];
    float dist[FLANN_MAX_K];
    /* FLANN may find fewer than k: its search heap holds as many branches
     * as there are vectors, so a small forest drops branches.  Its C API
     * then fills the unfound index slots from an uninitialised buffer of
     * its own (NNIndex::knnSearch's size_t copy; valgrind: "depends on
     * uninitialised value"), which would read as answers: a model twice,
     * another missing.  The distances are written for found neighbours
     * only, so a slot whose distance keeps our mark (L1 is never negative)
     * was not found, and its index is never looked at. */
    for (uint32_t i = 0; i < k; i++) dist[i] = -1.0f;
    struct FLANNParameters fp = ix->fp;
    if (fcti_fl.find_nn_index(ix->fl, (float *)q, 1, idx, dist, (int)k, &fp) != 0)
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
    if (used) *used = FCT_DB_METHOD_KDTREE;
    return (int)n;
}
