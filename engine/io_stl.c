/* STL reader, ASCII and binary.  A file whose size is 84 + 50 n, n being the
 * count at offset 80, is binary even when its header starts with "solid"
 * (many exporters write that).  STL is a triangle soup: vertices are welded
 * by exact position (-0.0 == 0.0) with a hash on the coordinates' bit
 * patterns, O(n), so a closed STL becomes a closed mesh. */
#include "io_internal.h"

#include <math.h>
#include <stdarg.h>
#include <string.h>
#include <strings.h>

/* ---- welding ----------------------------------------------------------------- */

typedef struct welder {
    double *pos;
    uint32_t nv, cap_v;
    uint64_t *slot; /* open addressing: (hash >> 32) << 32 | (vertex id + 1); 0 = empty */
    uint32_t mask;
    /* recently seen vertices, direct-mapped by hash: neighbouring triangles
     * share vertices, so most lookups end here without touching the table */
    uint64_t *recent_hash; /* recent_mask + 1 entries each */
    uint32_t *recent_id;
    uint32_t recent_mask;
} welder;

/* At most 16k entries (192 kB: stays in L2, spans a few thousand
 * triangles); small files get a small one. */
#define RECENT_MAX 16384u

static uint64_t hash3(const double *p)
{
    uint64_t h = 0x9E3779B97F4A7C15ull, b;
    for (int k = 0; k < 3; k++) {
        memcpy(&b, p + k, 8);
        h = (h ^ b) * 0xBF58476D1CE4E5B9ull;
        h ^= h >> 29;
    }
    return h;
}

static int weld_init(welder *w, uint64_t expect)
{
    memset(w, 0, sizeof *w);
    uint32_t cap = 1u << 8;
    while (cap < expect * 2 && cap < (1u << 31)) cap <<= 1;
    w->slot = calloc(cap, sizeof *w->slot);
    w->cap_v = cap / 2;
    w->pos = fct_malloc_array(w->cap_v, 3 * sizeof(double));
    uint32_t nr = 64;
    while (nr < RECENT_MAX && nr < expect) nr <<= 1;
    w->recent_mask = nr - 1;
    w->recent_hash = calloc(nr, sizeof *w->recent_hash);
    w->recent_id = calloc(nr, sizeof *w->recent_id);
    if (!w->slot || !w->pos || !w->recent_hash || !w->recent_id)
        return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    w->mask = cap - 1;
    return FCT_OK;
}

static int weld_rehash(welder *w)
{
    if (w->mask >= (1u << 31) - 1) return fct_error_set(FCT_ERR_LIMIT, "too many vertices");
    uint32_t cap = (w->mask + 1) * 2;
    uint64_t *s = calloc(cap, sizeof *s);
    double *p = realloc(w->pos, (size_t)(cap / 2) * 3 * sizeof(double));
    if (!s || !p) {
        free(s);
        if (p) w->pos = p;
        return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    }
    w->pos = p;
    w->cap_v = cap / 2;
    free(w->slot);
    w->slot = s;
    w->mask = cap - 1;
    for (uint32_t v = 0; v < w->nv; v++) {
        uint64_t hv = hash3(w->pos + 3 * (size_t)v);
        uint32_t h = (uint32_t)hv & w->mask;
        while (w->slot[h]) h = (h + 1) & w->mask;
        w->slot[h] = (hv & 0xffffffff00000000ull) | (v + 1);
    }
    return FCT_OK;
}

/* Index of the vertex at p (added when new), or FCT_NONE when out of memory.
 * The slot keeps the hash's high half, so a probe touches the positions only
 * on a likely match. */
static uint32_t weld(welder *w, double x, double y, double z)
{
    double p[3] = {x + 0.0, y + 0.0, z + 0.0}; /* -0.0 + 0.0 == +0.0 */
    if (w->nv >= w->cap_v && weld_rehash(w)) return FCT_NONE;
    uint64_t hv = hash3(p), tag = hv & 0xffffffff00000000ull;
    uint32_t rc = (uint32_t)(hv >> 40) & w->recent_mask;
    if (w->recent_hash[rc] == hv && w->recent_id[rc] < w->nv) {
        const double *q = w->pos + 3 * (size_t)w->recent_id[rc];
        if (q[0] == p[0] && q[1] == p[1] && q[2] == p[2]) return w->recent_id[rc];
    }
    w->recent_hash[rc] = hv;
    uint32_t h = (uint32_t)hv & w->mask;
    for (;;) {
        uint64_t s = w->slot[h];
        if (!s) break;
        if ((s & 0xffffffff00000000ull) == tag) {
            const double *q = w->pos + 3 * (size_t)((uint32_t)s - 1);
            if (q[0] == p[0] && q[1] == p[1] && q[2] == p[2]) {
                w->recent_id[rc] = (uint32_t)s - 1;
                return (uint32_t)s - 1;
            }
        }
        h = (h + 1) & w->mask;
    }
    memcpy(w->pos + 3 * (size_t)w->nv, p, sizeof p);
    w->slot[h] = tag | (w->nv + 1);
    w->recent_id[rc] = w->nv;
    return w->nv++;
}

/* Move the welded positions into a new mesh (trimmed to size). */
static int weld_finish(welder *w, fct_mesh **m)
{
    free(w->slot);
    w->slot = NULL;
    int rc = fcti_mesh_alloc(m, 0);
    if (rc) return rc;
    free((*m)->positions);
    double *p = realloc(w->pos, ((size_t)w->nv ? w->nv : 1) * 3 * sizeof(double));
    (*m)->positions = p ? p : w->pos;
    (*m)->n_vertices = w->nv;
    w->pos = NULL;
    return FCT_OK;
}

static void weld_free(welder *w)
{
    free(w->slot);
    free(w->pos);
    free(w->recent_hash);
    free(w->recent_id);
}

/* ---- binary ------------------------------------------------------------------- */

/* Binary STL holds floats, so its welder keys on the three 32-bit patterns
 * stored inline in the slot: a probe needs one cache line and never touches
 * the positions.  The table is a power of two sized once from the triangle
 * count (a closed mesh has about n / 2 vertices; it doubles if a soup has
 * more), and the slots of the triangles a few ahead are prefetched, so the
 * random accesses of a large file overlap instead of waiting one by one.
 * Vertices are numbered in order of first occurrence. */
typedef struct fslot {
    uint32_t k[3];
    uint32_t id; /* vertex + 1; 0 = empty */
} fslot;

typedef struct fwelder {
    fslot *slot;
    uint32_t mask, nv;
    double *pos; /* 3 * (mask + 1) / 2 */
} fwelder;

/* Triangles looked ahead for the prefetch: enough to cover a memory access. */
#define AHEAD 8u

static uint32_t fhash(const uint32_t *k)
{
    uint64_t h = ((uint64_t)k[0] << 32 | k[1]) * 0x9E3779B97F4A7C15ull;
    h ^= (h >> 32) ^ ((uint64_t)k[2] * 0xC2B2AE3D27D4EB4Full);
    h *= 0xBF58476D1CE4E5B9ull;
    return (uint32_t)(h >> 32);
}

static int fweld_alloc(fwelder *w, uint32_t cap)
{
    w->slot = fct_calloc_array(cap, sizeof *w->slot); /* huge pages: random probes */
    double *p = fct_realloc_array(w->pos, (size_t)(cap / 2), 3 * sizeof(double));
    if (p) w->pos = p;
    if (!w->slot || !p) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    w->mask = cap - 1;
    return FCT_OK;
}

static int fweld_grow(fwelder *w)
{
    if (w->mask >= (1u << 31) - 1) return fct_error_set(FCT_ERR_LIMIT, "too many vertices");
    fslot *old = w->slot;
    uint32_t n_old = w->mask + 1;
    int rc = fweld_alloc(w, n_old * 2);
    if (rc) {
        free(w->slot);
        w->slot = old;
        return rc;
    }
    for (uint32_t i = 0; i < n_old; i++) {
        if (!old[i].id) continue;
        uint32_t h = fhash(old[i].k) & w->mask;
        while (w->slot[h].id) h = (h + 1) & w->mask;
        w->slot[h] = old[i];
    }
    free(old);
    return FCT_OK;
}

/* Index of the vertex with key k (hash h), added when new; FCT_NONE when out
 * of memory. */
static uint32_t fweld(fwelder *w, const uint32_t *k, uint32_t h)
{
    for (uint32_t i = h & w->mask;; i = (i + 1) & w->mask) {
        fslot *s = w->slot + i;
        if (!s->id) {
            if (w->nv >= (w->mask + 1) / 2) {
                if (fweld_grow(w)) return FCT_NONE;
                return fweld(w, k, h);
            }
            memcpy(s->k, k, sizeof s->k);
            s->id = ++w->nv;
            double *p = w->pos + 3 * (size_t)(w->nv - 1);
            for (int j = 0; j < 3; j++) {
                float f;
                memcpy(&f, k + j, 4);
                p[j] = f;
            }
            return w->nv - 1;
        }
        if (s->k[0] == k[0] && s->k[1] == k[1] && s->k[2] == k[2]) return s->id - 1;
    }
}

/* Keys and hashes of triangle t's corners: bit patterns with -0.0 made +0.0.
 * Returns the corner (0..2) that is NaN or Inf, or -1. */
static int fkeys(const unsigned char *data, uint32_t t, uint32_t *k, uint32_t *h)
{
    const unsigned char *b = data + 84 + 50 * (size_t)t + 12;
    memcpy(k, b, 36);
    int bad = -1;
    for (int j = 8; j >= 0; j--) {
        uint32_t u = k[j];
        if (__BYTE_ORDER__ == __ORDER_BIG_ENDIAN__) u = __builtin_bswap32(u);
        if ((u & 0x7f800000u) == 0x7f800000u) bad = j / 3;
        if ((u & 0x7fffffffu) == 0) u = 0;
        k[j] = u;
    }
    for (int c = 0; c < 3; c++) h[c] = fhash(k + 3 * c);
    return bad;
}

static int read_binary(fct_mesh **out, const char *data, size_t size)
{
    uint32_t n;
    memcpy(&n, data + 80, 4);
    if (__BYTE_ORDER__ == __ORDER_BIG_ENDIAN__) n = __builtin_bswap32(n);
    if ((uint64_t)n * 50 + 84 != size) /* more than the file holds is a limit, as in OFF and PLY */
        return fct_error_set((uint64_t)n * 50 + 84 > size ? FCT_ERR_LIMIT : FCT_ERR_PARSE,
                             "offset 80: binary STL declares %u triangles (%llu bytes) but the "
                             "file has %zu bytes",
                             n, (unsigned long long)n * 50 + 84, size);
    fwelder w = {0};
    fct_mesh *m = NULL;
    const unsigned char *d = (const unsigned char *)data;
    uint32_t *tri = fct_malloc_array(n, 3 * sizeof(uint32_t));
    uint32_t cap = 1u << 8;
    while (cap < (uint64_t)n + 32 && cap < (1u << 31)) cap <<= 1; /* ~ 2 (n / 2) */
    int rc = tri ? fweld_alloc(&w, cap) : FCT_ERR_NOMEM;
    if (rc) goto done;
    uint32_t key[AHEAD][9], hash[AHEAD][3];
    for (uint32_t t = 0; t < n + AHEAD; t++) {
        if (t >= AHEAD) { /* the triangle looked at AHEAD steps ago */
            uint32_t u = t - AHEAD, *k = key[u % AHEAD], *h = hash[u % AHEAD];
            for (int c = 0; c < 3; c++) {
                uint32_t v = fweld(&w, k + 3 * c, h[c]);
                if (v == FCT_NONE) {
                    rc = FCT_ERR_NOMEM;
                    goto done;
                }
                tri[3 * (size_t)u + c] = v;
            }
            if ((u & 0xffff) == 0) fcti_io_progress(data + 84 + 50 * (size_t)u);
        }
        if (t < n) { /* look ahead: keys, finiteness, prefetch */
            uint32_t *k = key[t % AHEAD], *h = hash[t % AHEAD];
            int bad = fkeys(d, t, k, h);
            if (bad >= 0) {
                rc = fct_error_set(FCT_ERR_PARSE,
                                   "offset %zu: triangle %u: coordinate is not finite",
                                   84 + 50 * (size_t)t + 12 + 12 * (size_t)bad, t);
                goto done;
            }
            for (int c = 0; c < 3; c++) __builtin_prefetch(w.slot + (h[c] & w.mask), 1);
        }
    }
    free(w.slot);
    w.slot = NULL;
    if ((rc = fcti_mesh_alloc(&m, 0))) goto done;
    free(m->positions);
    double *p = realloc(w.pos, ((size_t)w.nv ? w.nv : 1) * 3 * sizeof(double));
    m->positions = p ? p : w.pos;
    m->n_vertices = w.nv;
    w.pos = NULL;
    rc = fcti_mesh_take_faces(m, n, NULL, tri, NULL, NULL);
    tri = NULL;
done:
    free(tri);
    free(w.slot);
    free(w.pos);
    if (rc) {
        fct_mesh_free(m);
        return rc;
    }
    *out = m;
    return FCT_OK;
}

/* ---- ASCII -------------------------------------------------------------------- */

static int kw(fcti_text *t, const char *w)
{
    size_t n = strlen(w);
    if ((size_t)(t->end - t->p) < n || strncasecmp(t->p, w, n) || !fcti_is_sep(t, t->p + n))
        return 0;
    t->p += n;
    return 1;
}

/* The ASCII reader's one pass.  It is long on purpose: it is the hot loop
 * of reading (every byte goes through it and every vertex through the
 * welder), kept in one body so the cursor and the welder stay in locals. */
static int read_ascii(fct_mesh **out, const char *data, size_t size)
{
    fcti_text t;
    welder w;
    fcti_faces fb;
    fct_mesh *m = NULL;
    uint32_t loop[64];
    int rc;
    memset(&fb, 0, sizeof fb);
    fcti_text_init(&t, data, size);
    /* ~ 250 bytes per facet in typical ASCII STL */
    size_t hint = size / 250 < (1u << 20) ? size / 250 : (1u << 20);
    if ((rc = weld_init(&w, hint / 2 + 16)) || (rc = fcti_faces_init(&fb, hint + 16, 0))) goto done;
    int in_solid = 0, in_facet = 0, in_loop = 0, nloop = 0;
    for (uint64_t k = 0;; k++) {
        fcti_skip_space(&t, 0);
        if (t.p >= t.end) break;
        if ((k & 0xffff) == 0) fcti_io_progress(t.p);
        if (kw(&t, "vertex")) {
            if (!in_loop) {
                rc = fcti_text_error(FCT_ERR_PARSE, &t, "'vertex' outside 'outer loop'");
                goto done;
            }
            double c[3];
            for (int j = 0; j < 3; j++) {
                fcti_skip_blank(&t);
                const char *q = fct_parse_double(c + j, t.p, t.end);
                if (!q || !fcti_is_sep(&t, q)) {
                    rc =
                        fcti_text_error(FCT_ERR_PARSE, &t, "expected 3 coordinates after 'vertex'");
                    goto done;
                }
                if (!fcti_coord_ok(c[j])) {
                    char why[128];
                    rc = fcti_text_error(FCT_ERR_PARSE, &t, "%s",
                                         fcti_coord_problem(why, sizeof why, c[j]));
                    goto done;
                }
                t.p = q;
            }
            if (nloop == (int)(sizeof loop / sizeof loop[0])) {
                rc =
                    fcti_text_error(FCT_ERR_LIMIT, &t, "more than %d vertices in one facet", nloop);
                goto done;
            }
            uint32_t v = weld(&w, c[0], c[1], c[2]);
            if (v == FCT_NONE) {
                rc = FCT_ERR_NOMEM;
                goto done;
            }
            loop[nloop++] = v;
        } else if (kw(&t, "facet")) {
            if (in_facet) {
                rc = fcti_text_error(FCT_ERR_PARSE, &t, "missing 'endfacet'");
                goto done;
            }
            in_solid = in_facet = 1;
            fcti_skip_line(&t);
        } else if (kw(&t, "solid")) {
            in_solid = 1;
            fcti_skip_line(&t);
        } else if (kw(&t, "outer")) {
            if (!in_solid) {
                rc = fcti_text_error(FCT_ERR_PARSE, &t, "'outer loop' outside a solid");
                goto done;
            }
            in_loop = 1;
            nloop = 0;
            fcti_skip_line(&t);
        } else if (kw(&t, "endloop")) {
            if (!in_loop || nloop < 3) {
                rc = fcti_text_error(FCT_ERR_PARSE, &t, "facet with %d vertices", nloop);
                goto done;
            }
            uint32_t *ix = fcti_faces_add(&fb, (uint32_t)nloop);
            if (!ix) {
                rc = FCT_ERR_NOMEM;
                goto done;
            }
            memcpy(ix, loop, (size_t)nloop * sizeof *loop);
            in_loop = 0;
        } else if (kw(&t, "endfacet") || kw(&t, "endsolid")) {
            in_facet = 0;
            if (in_loop) {
                rc = fcti_text_error(FCT_ERR_PARSE, &t, "missing 'endloop'");
                goto done;
            }
            fcti_skip_line(&t);
        } else {
            const char *s = t.p;
            while (!fcti_is_sep(&t, s) && s - t.p < 20) s++;
            rc = fcti_text_error(FCT_ERR_PARSE, &t, "unexpected '%.*s' in ASCII STL",
                                 (int)(s - t.p), t.p);
            goto done;
        }
    }
    if (in_loop || in_facet) {
        rc = fcti_text_error(FCT_ERR_PARSE, &t, "unexpected end of file inside a facet");
        goto done;
    }
    if ((rc = weld_finish(&w, &m))) goto done;
    rc = fcti_faces_finish(&fb, m);
done:
    weld_free(&w);
    fcti_faces_free(&fb);
    if (rc) {
        fct_mesh_free(m);
        return rc;
    }
    *out = m;
    return FCT_OK;
}

int fcti_read_stl(fct_mesh **out, const char *data, size_t size)
{
    *out = NULL;
    if (size >= 84) {
        uint32_t n;
        memcpy(&n, data + 80, 4);
        if (__BYTE_ORDER__ == __ORDER_BIG_ENDIAN__) n = __builtin_bswap32(n);
        if ((uint64_t)n * 50 + 84 == size) return read_binary(out, data, size);
    }
    const char *p = data, *e = data + size;
    while (p < e && (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')) p++;
    /* "solid" starts ASCII files, and the header of some binary ones: a NUL
     * byte early on tells them apart when the size does not. */
    size_t probe = size < 512 ? size : 512;
    if (e - p >= 5 && !strncasecmp(p, "solid", 5) && !memchr(data, '\0', probe))
        return read_ascii(out, data, size);
    if (size >= 84) return read_binary(out, data, size);
    return fct_error_set(FCT_ERR_PARSE,
                         "offset 0: not an STL file (too short for binary, no 'solid')");
}
