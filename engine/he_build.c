/* The half-edge (DCEL) view of a triangle mesh: twins found in O(n).
 *
 * Half-edges of triangle t are 3t, 3t+1, 3t+2, so next, prev, origin and face
 * are arithmetic and only the twin is stored.  Every half-edge is put in the
 * bucket of its smaller end vertex by a counting sort; within a bucket the
 * half-edges on one undirected edge are adjacent once sorted by the other end
 * vertex (buckets hold about six entries, so an insertion sort does it).
 *
 * Meshes whose vertex order is scattered (shuffled files, some exporters)
 * make every count and fill of that sort a cache miss.  For them the
 * half-edges are first split by vertex range into partitions of
 * PART_VERTS vertices (sequential writes into a few hundred streams), and
 * each partition is then counting-sorted and matched in cache.  Buckets are
 * visited in the same vertex order and sorted the same way, so both paths
 * give identical results.
 *
 * Edges that are not a clean pair (one half-edge: border; two with the same
 * direction: misoriented; three or more: non-manifold) keep twin FCT_NONE, so
 * walkers see the mesh cut there.  Their kind is kept per half-edge (one
 * byte) and the misoriented and non-manifold ones are also listed as groups,
 * which is what the check and the re-orientation need.
 */
#include "engine_internal.h"
#include "he_internal.h"

#include <string.h>

struct fct_halfedge {
    const fct_mesh *mesh;
    uint32_t *twin; /* 3 * n_triangles */
    uint8_t *kind;  /* 3 * n_triangles, enum fct_halfedge_kind */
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

void fct_halfedge_counts_get(fct_halfedge_counts *c, const fct_halfedge *he) { *c = he->counts; }

uint32_t fct_halfedge_cut_edges(const uint32_t **offsets, const uint32_t **hes,
                                const fct_halfedge *he)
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

/* Pair the half-edges of bucket v (k: its n entries, any order): sort them
 * by (other vertex, half-edge), then one group per undirected edge. */
static inline int match_bucket(fct_halfedge *he, const uint32_t *tri, uint64_t *k, uint32_t n,
                               uint32_t v, int packed, unsigned sh, fct_halfedge_counts *c)
{
    if (n > 1) sort_bucket(k, n);
    for (uint32_t i = 0; i < n;) {
        uint32_t j = i + 1;
        while (j < n && (k[j] >> 32) == (k[i] >> 32)) j++;
        uint32_t g = j - i;
        uint32_t h0 = (uint32_t)k[i] >> sh;
        c->edges++;
        if (g == 1) {
            he->twin[h0] = FCT_NONE;
            he->kind[h0] = FCT_HALFEDGE_BORDER;
            c->border_edges++;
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
                he->kind[h0] = he->kind[h1] = FCT_HALFEDGE_MISORIENTED;
                c->misoriented_edges++;
                int rc = push_cut(he, k + i, 2, sh);
                if (rc) return rc;
            }
        } else {
            for (uint32_t q = i; q < j; q++) {
                he->twin[(uint32_t)k[q] >> sh] = FCT_NONE;
                he->kind[(uint32_t)k[q] >> sh] = FCT_HALFEDGE_NONMANIFOLD;
            }
            c->nonmanifold_edges++;
            int rc = push_cut(he, k + i, g, sh);
            if (rc) return rc;
        }
        i = j;
    }
    return FCT_OK;
}

/* Bucket entry of half-edge h = (a -> b): the larger vertex above, h (and,
 * packed, "starts at the smaller vertex" in bit 0) below. */
static inline uint64_t entry(uint32_t a, uint32_t b, uint32_t h, unsigned sh)
{
    uint32_t lo = a < b ? a : b, hi = a ^ b ^ lo;
    return (uint64_t)hi << 32 | (uint64_t)h << sh | (sh & (a < b));
}

static int out_of_range(size_t h)
{
    return fct_error_set(FCT_ERR_INVALID, "halfedge: triangle %zu: vertex index out of range",
                         h / 3);
}

/* cnt[(min(a, b) >> shift) + 1]++ for every half-edge a -> b, checking the
 * vertex indices on the way. */
static int count_smaller(const uint32_t *tri, size_t nh, uint32_t nv, unsigned shift, uint32_t *cnt)
{
    for (size_t h = 0; h < nh; h++) {
        uint32_t a = tri[h], b = tri[fct_halfedge_next((uint32_t)h)];
        if (a >= nv || b >= nv) return out_of_range(h);
        cnt[((a < b ? a : b) >> shift) + 1]++;
    }
    return FCT_OK;
}

#define PART_SHIFT 13u /* 8192 vertices: a partition's buckets fit in L2 */
#define PART_VERTS (1u << PART_SHIFT)
#define PF_AHEAD 64u /* twin prefetch distance, in half-edges */

/* Is the vertex order scattered?  Samples up to 4096 triangles spread over
 * the mesh and calls it so when more than a quarter span more than 2^16
 * vertex ids (a generated grid or a scanner's mesh spans a row or two). */
static int scattered(const fct_mesh *m)
{
    const uint32_t nt = m->n_triangles;
    if (m->n_vertices < 16 * PART_VERTS) return 0;
    uint32_t n = nt < 4096 ? nt : 4096, far = 0;
    for (uint32_t i = 0; i < n; i++) {
        const uint32_t *v = m->triangles + 3 * (size_t)((uint64_t)i * nt / n);
        uint32_t lo = v[0], hi = v[0];
        for (int k = 1; k < 3; k++) {
            lo = v[k] < lo ? v[k] : lo;
            hi = v[k] > hi ? v[k] : hi;
        }
        far += hi - lo > (1u << 16);
    }
    return 4 * far > n;
}

/* The partitioned build (see the top of the file). */
static int build_partitioned(fct_halfedge *he, const fct_mesh *m, unsigned sh)
{
    const uint32_t nv = m->n_vertices, *tri = m->triangles;
    const size_t nh = 3 * (size_t)m->n_triangles;
    const uint32_t np = (uint32_t)(((size_t)nv + PART_VERTS - 1) >> PART_SHIFT);
    const int packed = sh != 0;
    int rc = FCT_OK;
    uint32_t *pstart = fct_calloc_array((size_t)np + 1, sizeof *pstart);
    uint64_t *ent = fct_malloc_array(nh, sizeof *ent);
    uint16_t *low = fct_malloc_array(nh, sizeof *low);
    uint32_t *lstart = fct_malloc_array(PART_VERTS + 1, sizeof *lstart);
    uint64_t *scratch = NULL;
    if (!pstart || !ent || !low || !lstart) {
        rc = fct_error_set(FCT_ERR_NOMEM, "out of memory building half-edges (%zu)", nh);
        goto done;
    }
    if ((rc = count_smaller(tri, nh, nv, PART_SHIFT, pstart))) goto done;
    size_t max_part = 0;
    for (uint32_t q = 0; q < np; q++) {
        if (pstart[q + 1] > max_part) max_part = pstart[q + 1];
        pstart[q + 1] += pstart[q];
    }
    /* Scatter into the partitions; pstart[q] advances to the start of q + 1. */
    for (size_t t = 0; t < nh; t += 3) {
        uint32_t v[3] = {tri[t], tri[t + 1], tri[t + 2]};
        for (uint32_t k = 0; k < 3; k++) {
            uint32_t a = v[k], b = v[k == 2 ? 0 : k + 1], lo = a < b ? a : b;
            uint32_t at = pstart[lo >> PART_SHIFT]++;
            ent[at] = entry(a, b, (uint32_t)t + k, sh);
            low[at] = (uint16_t)(lo & (PART_VERTS - 1));
        }
    }
    scratch = fct_malloc_array(max_part ? max_part : 1, sizeof *scratch);
    if (!scratch) {
        rc = fct_error_set(FCT_ERR_NOMEM, "out of memory building half-edges (%zu)", nh);
        goto done;
    }
    memset(he->kind, FCT_HALFEDGE_PAIRED, nh);
    fct_halfedge_counts c = {0, 0, 0, 0};
    uint32_t p0 = 0;
    for (uint32_t q = 0; q < np; q++) {
        uint32_t p1 = pstart[q];
        uint32_t base = q << PART_SHIFT;
        uint32_t nloc = nv - base < PART_VERTS ? nv - base : PART_VERTS;
        memset(lstart, 0, ((size_t)nloc + 1) * sizeof *lstart);
        for (uint32_t i = p0; i < p1; i++) lstart[low[i] + 1]++;
        for (uint32_t l = 0; l < nloc; l++) lstart[l + 1] += lstart[l];
        for (uint32_t i = p0; i < p1; i++) scratch[lstart[low[i]]++] = ent[i];
        /* The twin writes are the remaining scattered accesses: start them
         * PF_AHEAD entries early (the partition's half-edges are all known). */
        const uint32_t npart = p1 - p0;
        uint32_t pf = 0;
        uint32_t b0 = 0;
        for (uint32_t l = 0; l < nloc; l++) {
            uint32_t b1 = lstart[l];
#if defined(__GNUC__)
            for (; pf < b1 + PF_AHEAD && pf < npart; pf++)
                __builtin_prefetch(he->twin + ((uint32_t)scratch[pf] >> sh), 1);
#endif
            if ((rc = match_bucket(he, tri, scratch + b0, b1 - b0, base + l, packed, sh, &c)))
                goto done;
            b0 = b1;
        }
        p0 = p1;
    }
    he->counts = c;
done:
    free(pstart);
    free(ent);
    free(low);
    free(lstart);
    free(scratch);
    return rc;
}

#if FCT_DEBUG_CHECKS_ON
/* The structure's invariants (debug builds): twins are mutual, distinct and
 * run the other way along the same edge; exactly the paired half-edges have
 * one; next and face are the triangle's. */
static void assert_consistent(const fct_halfedge *he, const fct_mesh *m)
{
    const uint32_t *tri = m->triangles;
    for (size_t i = 0; i < 3 * (size_t)m->n_triangles; i++) {
        uint32_t h = (uint32_t)i, t = he->twin[h];
        FCT_ASSERT(fct_halfedge_next(fct_halfedge_next(fct_halfedge_next(h))) == h);
        FCT_ASSERT(fct_halfedge_face(fct_halfedge_next(h)) == fct_halfedge_face(h));
        FCT_ASSERT((t != FCT_NONE) == (he->kind[h] == FCT_HALFEDGE_PAIRED));
        if (t == FCT_NONE) continue;
        FCT_ASSERT(t != h && t < 3 * (size_t)m->n_triangles && he->twin[t] == h);
        FCT_ASSERT(tri[t] == tri[fct_halfedge_next(h)] && tri[fct_halfedge_next(t)] == tri[h]);
    }
}
#else
#define assert_consistent(he, m) ((void)0)
#endif

int fct_halfedge_new(fct_halfedge **out, const fct_mesh *m)
{
    int rc = FCT_OK;
    fct_halfedge *he = NULL;
    uint32_t *start = NULL;
    uint64_t *bucket = NULL;
    if (out) *out = NULL;
    if (!out || !m) return fct_error_set(FCT_ERR_INVALID, "halfedge: NULL argument");
    const uint32_t nv = m->n_vertices;
    const size_t nh = 3 * (size_t)m->n_triangles;
    const uint32_t *tri = m->triangles;

    he = calloc(1, sizeof *he);
    if (!he) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    he->mesh = m;
    he->cut_offsets = malloc(64 * sizeof *he->cut_offsets);
    he->twin = fct_malloc_array(nh, sizeof *he->twin);
    he->kind = fct_malloc_array(nh, 1);
    if (!he->cut_offsets || !he->twin || !he->kind) {
        rc = fct_error_set(FCT_ERR_NOMEM, "out of memory building half-edges (%zu)", nh);
        goto done;
    }
    he->cap_cut = 64;
    he->cut_offsets[0] = 0;
    /* The low word holds h, shifted left by one with "starts at the smaller
     * vertex" in bit 0 when h fits in 31 bits (always, short of 715 million
     * triangles), which saves two scattered reads of the triangles per edge. */
    const int packed = nh <= 0x7fffffffu;
    const unsigned sh = packed ? 1u : 0u;
    if (scattered(m)) {
        rc = build_partitioned(he, m, sh);
        goto done;
    }
    start = fct_calloc_array((size_t)nv + 1, sizeof *start);
    bucket = fct_malloc_array(nh, sizeof *bucket);
    if (!start || !bucket) {
        rc = fct_error_set(FCT_ERR_NOMEM, "out of memory building half-edges (%zu)", nh);
        goto done;
    }

    /* Counting sort by the smaller end vertex: start[v + 1] counts bucket v. */
    if ((rc = count_smaller(tri, nh, nv, 0, start))) goto done;
    for (uint32_t v = 0; v < nv; v++) start[v + 1] += start[v];
    /* Fill: start[v] then advances to the end of bucket v (= start of v + 1). */
    for (size_t t = 0; t < nh; t += 3) {
        uint32_t v0 = tri[t], v1 = tri[t + 1], v2 = tri[t + 2], h = (uint32_t)t;
        uint32_t l0 = v0 < v1 ? v0 : v1, l1 = v1 < v2 ? v1 : v2, l2 = v2 < v0 ? v2 : v0;
        bucket[start[l0]++] = entry(v0, v1, h, sh);
        bucket[start[l1]++] = entry(v1, v2, h + 1, sh);
        bucket[start[l2]++] = entry(v2, v0, h + 2, sh);
    }
    /* Paired is the common kind: write it in one sequential sweep and only
     * the exceptions below. */
    memset(he->kind, FCT_HALFEDGE_PAIRED, nh);

    uint32_t b0 = 0;
    fct_halfedge_counts c = {0, 0, 0, 0};
    for (uint32_t v = 0; v < nv; v++) {
        uint32_t b1 = start[v];
        if ((rc = match_bucket(he, tri, bucket + b0, b1 - b0, v, packed, sh, &c))) goto done;
        b0 = b1;
    }
    he->counts = c;

done:
    free(start);
    free(bucket);
    if (rc) {
        fct_halfedge_free(he);
        he = NULL;
    } else {
        assert_consistent(he, m);
    }
    *out = he;
    return rc;
}
