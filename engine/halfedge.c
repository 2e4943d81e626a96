/* The half-edge (DCEL) view of a triangle mesh: twins found in O(n).
 *
 * Half-edges of triangle t are 3t, 3t+1, 3t+2, so next, prev, origin and face
 * are arithmetic and only the twin is stored.  Every half-edge is put in the
 * bucket of its smaller end vertex by a counting sort; within a bucket the
 * half-edges on one undirected edge are adjacent once sorted by the other end
 * vertex (buckets hold about six entries, so an insertion sort does it).
 *
 * Edges that are not a clean pair (one half-edge: border; two with the same
 * direction: misoriented; three or more: non-manifold) keep twin FCT_NONE, so
 * walkers see the mesh cut there.  Their kind is kept per half-edge (one
 * byte) and the misoriented and non-manifold ones are also listed as groups,
 * which is what the check and the re-orientation need.
 */
#include "engine_internal.h"
#include "halfedge_internal.h"

#include <string.h>

struct fct_halfedge {
    const fct_mesh *mesh;
    uint32_t *twin;  /* 3 * n_triangles */
    uint8_t *kind;   /* 3 * n_triangles, enum fct_he_kind */
    fct_halfedge_counts counts;
    uint32_t n_cut;        /* groups: misoriented pairs and non-manifold edges */
    uint32_t *cut_offsets; /* n_cut + 1 */
    uint32_t *cut_hes;     /* cut_offsets[n_cut] half-edges, grouped by edge */
    uint32_t cap_cut, cap_cut_hes;
};

void fct_halfedge_free(fct_halfedge *he)
{
    if (!he) return;
    free(he->twin);
    free(he->kind);
    free(he->cut_offsets);
    free(he->cut_hes);
    free(he);
}

const uint32_t *fct_halfedge_twins(const fct_halfedge *he) { return he->twin; }

const fct_mesh *fct_halfedge_mesh(const fct_halfedge *he) { return he->mesh; }

const uint8_t *fct_halfedge_kinds(const fct_halfedge *he) { return he->kind; }

void fct_halfedge_counts_get(const fct_halfedge *he, fct_halfedge_counts *c) { *c = he->counts; }

uint32_t fct_halfedge_cut_edges(const fct_halfedge *he, const uint32_t **offsets,
                                const uint32_t **hes)
{
    if (offsets) *offsets = he->cut_offsets;
    if (hes) *hes = he->cut_hes;
    return he->n_cut;
}

/* Append one cut group (k half-edges from keys' low words shifted right by
 * sh).  Amortised O(k). */
static int push_cut(fct_halfedge *he, const uint64_t *keys, uint32_t k, unsigned sh)
{
    uint32_t used = he->cut_offsets[he->n_cut];
    if (he->n_cut + 2 > he->cap_cut) {
        uint32_t cap = he->cap_cut ? 2 * he->cap_cut : 64;
        uint32_t *p = realloc(he->cut_offsets, (size_t)cap * sizeof *p);
        if (!p) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
        he->cut_offsets = p;
        he->cap_cut = cap;
    }
    if ((size_t)used + k > he->cap_cut_hes) {
        size_t cap = he->cap_cut_hes ? 2 * (size_t)he->cap_cut_hes : 256;
        while (cap < (size_t)used + k) cap *= 2;
        if (cap > UINT32_MAX) cap = UINT32_MAX;
        uint32_t *p = realloc(he->cut_hes, cap * sizeof *p);
        if (!p) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
        he->cut_hes = p;
        he->cap_cut_hes = (uint32_t)cap;
    }
    for (uint32_t i = 0; i < k; i++) he->cut_hes[used + i] = (uint32_t)keys[i] >> sh;
    he->n_cut++;
    he->cut_offsets[he->n_cut] = used + k;
    return FCT_OK;
}

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

/* Sort one bucket by (other vertex, half-edge). */
static void sort_bucket(uint64_t *k, uint32_t n)
{
    if (n > 24) {
        qsort(k, n, sizeof *k, cmp_u64);
        return;
    }
    for (uint32_t i = 1; i < n; i++) {
        uint64_t x = k[i];
        uint32_t j = i;
        while (j > 0 && k[j - 1] > x) {
            k[j] = k[j - 1];
            j--;
        }
        k[j] = x;
    }
}

int fct_halfedge_new(fct_halfedge **out, const fct_mesh *m)
{
    int rc = FCT_OK;
    fct_halfedge *he = NULL;
    uint32_t *start = NULL;
    uint64_t *bucket = NULL;
    if (!out || !m) return fct_error_set(FCT_ERR_INVALID, "halfedge: NULL argument");
    *out = NULL;
    const uint32_t nv = m->n_vertices;
    const size_t nh = 3 * (size_t)m->n_triangles;
    const uint32_t *tri = m->triangles;

    he = calloc(1, sizeof *he);
    if (!he) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    he->mesh = m;
    he->cut_offsets = malloc(64 * sizeof *he->cut_offsets);
    he->twin = fcti_big_alloc(nh, sizeof *he->twin, 0);
    he->kind = fcti_big_alloc(nh, 1, 0);
    start = fcti_big_alloc((size_t)nv + 1, sizeof *start, 1);
    bucket = fcti_big_alloc(nh, sizeof *bucket, 0);
    if (!he->cut_offsets || !he->twin || !he->kind || !start || !bucket) {
        rc = fct_error_set(FCT_ERR_NOMEM, "out of memory building half-edges (%zu)", nh);
        goto done;
    }
    he->cap_cut = 64;
    he->cut_offsets[0] = 0;

    /* Counting sort by the smaller end vertex: start[v + 1] counts bucket v. */
    for (size_t h = 0; h < nh; h++) {
        uint32_t a = tri[h], b = tri[fct_he_next((uint32_t)h)];
        if (a >= nv || b >= nv) {
            rc = fct_error_set(FCT_ERR_INVALID, "halfedge: triangle %zu: vertex index out of range",
                               h / 3);
            goto done;
        }
        start[(a < b ? a : b) + 1]++;
    }
    for (uint32_t v = 0; v < nv; v++) start[v + 1] += start[v];
    /* Fill: start[v] then advances to the end of bucket v (= start of v + 1).
     * The low word holds h, shifted left by one with "starts at the smaller
     * vertex" in bit 0 when h fits in 31 bits (always, short of 715 million
     * triangles), which saves two scattered reads of the triangles per edge. */
    const int packed = nh <= 0x7fffffffu;
    const unsigned sh = packed ? 1u : 0u;
    for (size_t t = 0; t < nh; t += 3) {
        uint32_t v0 = tri[t], v1 = tri[t + 1], v2 = tri[t + 2];
        uint32_t lo, hi, h = (uint32_t)t;
        lo = v0 < v1 ? v0 : v1, hi = v0 ^ v1 ^ lo;
        bucket[start[lo]++] = (uint64_t)hi << 32 | (uint64_t)h << sh | (sh & (v0 < v1));
        lo = v1 < v2 ? v1 : v2, hi = v1 ^ v2 ^ lo;
        bucket[start[lo]++] = (uint64_t)hi << 32 | (uint64_t)(h + 1) << sh | (sh & (v1 < v2));
        lo = v2 < v0 ? v2 : v0, hi = v2 ^ v0 ^ lo;
        bucket[start[lo]++] = (uint64_t)hi << 32 | (uint64_t)(h + 2) << sh | (sh & (v2 < v0));
    }
    /* Paired is the common kind: write it in one sequential sweep and only
     * the exceptions below. */
    memset(he->kind, FCT_HE_PAIRED, nh);

    uint32_t b0 = 0;
    fct_halfedge_counts c = {0, 0, 0, 0};
    for (uint32_t v = 0; v < nv; v++) {
        uint32_t b1 = start[v];
        uint64_t *k = bucket + b0;
        uint32_t n = b1 - b0;
        b0 = b1;
        if (n > 1) sort_bucket(k, n);
        for (uint32_t i = 0; i < n;) {
            uint32_t j = i + 1;
            while (j < n && (k[j] >> 32) == (k[i] >> 32)) j++;
            uint32_t g = j - i;
            uint32_t h0 = (uint32_t)k[i] >> sh;
            c.edges++;
            if (g == 1) {
                he->twin[h0] = FCT_NONE;
                he->kind[h0] = FCT_HE_BORDER;
                c.border_edges++;
            } else if (g == 2) {
                uint32_t h1 = (uint32_t)k[i + 1] >> sh;
                /* Opposite directions iff exactly one starts at v. */
                int d0 = packed ? (int)(k[i] & 1) : tri[h0] == v;
                int d1 = packed ? (int)(k[i + 1] & 1) : tri[h1] == v;
                if (d0 != d1) {
                    he->twin[h0] = h1;
                    he->twin[h1] = h0;
                } else {
                    he->twin[h0] = he->twin[h1] = FCT_NONE;
                    he->kind[h0] = he->kind[h1] = FCT_HE_MISORIENTED;
                    c.misoriented_edges++;
                    if ((rc = push_cut(he, k + i, 2, sh))) goto done;
                }
            } else {
                for (uint32_t q = i; q < j; q++) {
                    he->twin[(uint32_t)k[q] >> sh] = FCT_NONE;
                    he->kind[(uint32_t)k[q] >> sh] = FCT_HE_NONMANIFOLD;
                }
                c.nonmanifold_edges++;
                if ((rc = push_cut(he, k + i, g, sh))) goto done;
            }
            i = j;
        }
    }
    he->counts = c;

done:
    free(start);
    free(bucket);
    if (rc) {
        fct_halfedge_free(he);
        he = NULL;
    }
    *out = he;
    return rc;
}
