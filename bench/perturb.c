/* Mesh perturbations for bench_descriptor (see perturb.h).  Compiled into the
 * benchmark by #include, since bench/ builds one executable per bench_*.c. */
#include "perturb.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

const char *perturb_name(perturb_kind k)
{
    static const char *const names[PERTURB_N] = {"rot+order", "remesh", "decimate", "noise"};
    return (unsigned)k < PERTURB_N ? names[k] : "?";
}

static double gauss(uint64_t *rng)
{
    double u = fct_rand_unit(rng), v = fct_rand_unit(rng);
    if (u < 1e-300) u = 1e-300;
    return sqrt(-2 * log(u)) * cos(2 * M_PI * v);
}

static int copy_tris(fct_mesh **out, const fct_mesh *m, const double *pos, uint32_t nv,
                     const uint32_t *tris, uint32_t nt)
{
    return fct_mesh_new_copy(out, nv, pos ? pos : m->positions, nt, NULL, tris, NULL);
}

static int p_rot(fct_mesh **out, const fct_mesh *m, uint64_t *rng)
{
    int rc = copy_tris(out, m, NULL, m->n_vertices, m->triangles, m->n_triangles);
    if (rc) return rc;
    double ax[3] = {gauss(rng), gauss(rng), gauss(rng)}, R[9];
    fct_rotation_axis_angle(R, ax, 2 * M_PI * fct_rand_unit(rng));
    double s = exp(log(0.5) + fct_rand_unit(rng) * log(4.0));
    double t[3] = {gauss(rng), gauss(rng), gauss(rng)};
    fct_mesh_transform(*out, R, s, t);
    return fct_mesh_shuffle(*out, fct_rand_next(rng));
}

/* Edge key -> midpoint vertex, open addressing. */
typedef struct edge_map {
    uint64_t *key;
    uint32_t *val;
    size_t cap;
} edge_map;

static uint32_t edge_mid(edge_map *em, uint32_t a, uint32_t b, double *pos, uint32_t *nv,
                         const double *src)
{
    if (a > b) {
        uint32_t t = a;
        a = b;
        b = t;
    }
    uint64_t k = ((uint64_t)a << 32 | b) + 1;
    size_t h = (size_t)((k * 0x9E3779B97F4A7C15ull) >> 20) & (em->cap - 1);
    while (em->key[h] && em->key[h] != k) h = (h + 1) & (em->cap - 1);
    if (em->key[h] == k) return em->val[h];
    em->key[h] = k;
    uint32_t v = (*nv)++;
    for (int c = 0; c < 3; c++) pos[3u * v + c] = 0.5 * (src[3u * a + c] + src[3u * b + c]);
    em->val[h] = v;
    return v;
}

static int p_remesh(fct_mesh **out, const fct_mesh *m, uint64_t *rng)
{
    uint32_t nt = m->n_triangles;
    size_t cap = 1;
    while (cap < 4 * (size_t)nt) cap <<= 1;
    edge_map em = {calloc(cap, sizeof(uint64_t)), malloc(cap * sizeof(uint32_t)), cap};
    double *pos = malloc(sizeof(double) * 3 * ((size_t)m->n_vertices + 3 * (size_t)nt));
    uint32_t *tri = malloc(sizeof(uint32_t) * 12 * (size_t)nt);
    int rc = FCT_ERR_NOMEM;
    if (!em.key || !em.val || !pos || !tri) goto done;
    memcpy(pos, m->positions, sizeof(double) * 3 * m->n_vertices);
    uint32_t nv = m->n_vertices;
    for (uint32_t t = 0; t < nt; t++) {
        const uint32_t *v = m->triangles + 3u * t;
        uint32_t ab = edge_mid(&em, v[0], v[1], pos, &nv, m->positions);
        uint32_t bc = edge_mid(&em, v[1], v[2], pos, &nv, m->positions);
        uint32_t ca = edge_mid(&em, v[2], v[0], pos, &nv, m->positions);
        uint32_t q[12] = {v[0], ab, ca, ab, v[1], bc, ca, bc, v[2], ab, bc, ca};
        memcpy(tri + 12u * t, q, sizeof q);
    }
    rc = copy_tris(out, m, pos, nv, tri, 4 * nt);
    if (!rc) rc = fct_mesh_shuffle(*out, fct_rand_next(rng));
done:
    free(em.key);
    free(em.val);
    free(pos);
    free(tri);
    return rc;
}

/* Vertex clustering on a grid of cell size h: every vertex moves to the mean
 * of its cell, triangles that collapse are dropped.  Returns the triangle
 * count, or a negative status; builds the mesh only when `out` is not NULL. */
static long cluster(fct_mesh **out, const fct_mesh *m, double h, const double lo[3])
{
    uint32_t nv = m->n_vertices, nt = m->n_triangles;
    size_t cap = 1;
    while (cap < 2 * (size_t)nv) cap <<= 1;
    uint64_t *key = calloc(cap, sizeof(uint64_t));
    uint32_t *val = malloc(cap * sizeof(uint32_t)), *cell = malloc(sizeof(uint32_t) * nv);
    double *sum = calloc((size_t)nv * 4, sizeof(double));
    uint32_t *tri = malloc(sizeof(uint32_t) * 3 * (size_t)nt);
    long rc = FCT_ERR_NOMEM;
    if (!key || !val || !cell || !sum || !tri) goto done;
    uint32_t nc = 0;
    for (uint32_t v = 0; v < nv; v++) {
        const double *p = m->positions + 3u * v;
        uint64_t ix = (uint64_t)((p[0] - lo[0]) / h), iy = (uint64_t)((p[1] - lo[1]) / h),
                 iz = (uint64_t)((p[2] - lo[2]) / h);
        uint64_t k = ((ix << 42) | (iy << 21) | iz) + 1;
        size_t s = (size_t)((k * 0x9E3779B97F4A7C15ull) >> 17) & (cap - 1);
        while (key[s] && key[s] != k) s = (s + 1) & (cap - 1);
        if (!key[s]) {
            key[s] = k;
            val[s] = nc++;
        }
        uint32_t c = val[s];
        cell[v] = c;
        for (int d = 0; d < 3; d++) sum[4u * c + d] += p[d];
        sum[4u * c + 3] += 1;
    }
    uint32_t kept = 0;
    for (uint32_t t = 0; t < nt; t++) {
        uint32_t a = cell[m->triangles[3u * t]], b = cell[m->triangles[3u * t + 1]],
                 c = cell[m->triangles[3u * t + 2]];
        if (a == b || b == c || a == c) continue;
        tri[3u * kept] = a;
        tri[3u * kept + 1] = b;
        tri[3u * kept + 2] = c;
        kept++;
    }
    rc = kept;
    if (out) {
        double *pos = malloc(sizeof(double) * 3 * (nc ? nc : 1));
        if (!pos) {
            rc = FCT_ERR_NOMEM;
            goto done;
        }
        for (uint32_t c = 0; c < nc; c++)
            for (int d = 0; d < 3; d++) pos[3u * c + d] = sum[4u * c + d] / sum[4u * c + 3];
        int r = copy_tris(out, m, pos, nc, tri, kept);
        free(pos);
        if (r) rc = r;
    }
done:
    free(key);
    free(val);
    free(cell);
    free(sum);
    free(tri);
    return rc;
}

static int p_decimate(fct_mesh **out, const fct_mesh *m)
{
    double lo[3], hi[3];
    fct_mesh_bbox(lo, hi, m);
    double diag = sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                       (hi[2] - lo[2]) * (hi[2] - lo[2]));
    double target = 0.4 * m->n_triangles;
    /* bisect the cell size in log space for ~40 % of the triangles */
    double a = diag * 1e-5, b = diag * 0.2;
    for (int it = 0; it < 24; it++) {
        double h = sqrt(a * b);
        long n = cluster(NULL, m, h, lo);
        if (n < 0) return (int)n;
        if (n > target) a = h;
        else b = h;
    }
    long n = cluster(out, m, sqrt(a * b), lo);
    return n < 0 ? (int)n : FCT_OK;
}

static int p_noise(fct_mesh **out, const fct_mesh *m, uint64_t *rng)
{
    int rc = copy_tris(out, m, NULL, m->n_vertices, m->triangles, m->n_triangles);
    if (rc) return rc;
    fct_mesh *o = *out;
    double lo[3], hi[3];
    fct_mesh_bbox(lo, hi, m);
    double sigma =
        0.002 * sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                     (hi[2] - lo[2]) * (hi[2] - lo[2]));
    double *vn = calloc((size_t)m->n_vertices * 3, sizeof(double));
    if (!vn) return FCT_ERR_NOMEM;
    for (uint32_t t = 0; t < m->n_triangles; t++) {
        const uint32_t *v = m->triangles + 3u * t;
        const double *p0 = m->positions + 3u * v[0], *p1 = m->positions + 3u * v[1],
                     *p2 = m->positions + 3u * v[2];
        double e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
        double e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
        double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                       e1[0] * e2[1] - e1[1] * e2[0]};
        for (int k = 0; k < 3; k++)
            for (int d = 0; d < 3; d++) vn[3u * v[k] + d] += n[d];
    }
    for (uint32_t v = 0; v < m->n_vertices; v++) {
        double *n = vn + 3u * v;
        double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (!(l > 0)) continue;
        double g = gauss(rng) * sigma / l;
        for (int d = 0; d < 3; d++) o->positions[3u * v + d] += g * n[d];
    }
    free(vn);
    return FCT_OK;
}

int perturb_mesh(fct_mesh **out, const fct_mesh *m, perturb_kind kind, uint64_t seed)
{
    *out = NULL;
    uint64_t rng = seed * 0x2545F4914F6CDD1Dull + (uint64_t)kind;
    switch (kind) {
    case PERTURB_ROT: return p_rot(out, m, &rng);
    case PERTURB_REMESH: return p_remesh(out, m, &rng);
    case PERTURB_DECIMATE: return p_decimate(out, m);
    case PERTURB_NOISE: return p_noise(out, m, &rng);
    default: return fct_error_set(FCT_ERR_INVALID, "unknown perturbation %d", (int)kind);
    }
}
