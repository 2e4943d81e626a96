/* poly_test_util.h - what the polygonization tests share (tests/ only): a
 * polygonization run, its consistency checks and a cube of interior splits. */
#ifndef POLY_TEST_UTIL_H
#define POLY_TEST_UTIL_H

#include "facet_engine.h"
#include "fct_test.h"
#include <pthread.h>

typedef struct run {
    fct_mesh *m;
    fct_halfedge *he;
    fct_polygonization *p;
    fct_poly_view v;
    fct_poly_report rep;
    int rc;
} run;

static inline int run_poly(run *r, fct_mesh *m, const fct_poly_opts *o)
{
    memset(r, 0, sizeof *r);
    r->m = m;
    r->rc = fct_halfedge_new(&r->he, m);
    if (r->rc) return r->rc;
    r->rc = fct_poly_new(&r->p, m, r->he, o);
    if (r->rc) return r->rc;
    fct_poly_view_get(&r->v, r->p);
    r->rc = fct_poly_report_get(&r->rep, r->p);
    return r->rc;
}

static inline void run_free(run *r)
{
    fct_poly_free(r->p);
    fct_halfedge_free(r->he);
    fct_mesh_free(r->m);
    memset(r, 0, sizeof *r);
}

static inline fct_poly_opts opts_eps(double eps)
{
    fct_poly_opts o;
    fct_poly_opts_default(&o);
    o.eps = eps;
    return o;
}

/* Every triangle in exactly one region, region arrays consistent. */
static inline void check_partition(const run *r)
{
    const fct_poly_view *v = &r->v;
    uint32_t *cnt = calloc(v->n_regions ? v->n_regions : 1, sizeof *cnt);
    uint8_t *seen = calloc(v->n_triangles, 1);
    int bad = 0;
    for (uint32_t t = 0; t < v->n_triangles; t++) {
        if (v->tri_region[t] >= v->n_regions) {
            bad++;
            continue;
        }
        cnt[v->tri_region[t]]++;
    }
    CHECK_EQ_INT(bad, 0);
    uint64_t sum = 0;
    for (uint32_t g = 0; g < v->n_regions; g++) {
        CHECK_EQ_INT(cnt[g], v->region_size[g]);
        CHECK_EQ_INT(v->tri_region[v->region_base[g]], g);
        sum += v->region_size[g];
        for (uint32_t i = v->region_tri_offsets[g]; i < v->region_tri_offsets[g + 1]; i++) {
            uint32_t t = v->region_tris[i];
            if (seen[t] || v->tri_region[t] != g) bad++;
            seen[t] = 1;
        }
    }
    CHECK_EQ_INT(sum, v->n_triangles);
    CHECK_EQ_INT(bad, 0);
    CHECK_EQ_INT(v->loop_offsets[v->n_loops], v->polygon_space);
    CHECK_EQ_INT(v->region_loops[v->n_regions], v->n_loops);
    for (uint32_t i = 0; i < v->polygon_space; i++)
        if (v->loop_verts[i] >= v->n_vertices) bad++;
    CHECK_EQ_INT(bad, 0);
    free(cnt);
    free(seen);
}

typedef struct dedge {
    uint32_t a, b;
} dedge;

static inline int cmp_dedge(const void *x, const void *y)
{
    const dedge *p = x, *q = y;
    if (p->a != q->a) return p->a < q->a ? -1 : 1;
    if (p->b != q->b) return p->b < q->b ? -1 : 1;
    return 0;
}

/* Closed output: every directed loop edge appears once and its reverse once. */
static inline int output_closed(const fct_poly_view *v)
{
    dedge *e = malloc((v->polygon_space + 1) * sizeof *e);
    uint32_t n = 0;
    for (uint32_t l = 0; l < v->n_loops; l++) {
        uint32_t a = v->loop_offsets[l], b = v->loop_offsets[l + 1];
        for (uint32_t i = a; i < b; i++) {
            e[n].a = v->loop_verts[i];
            e[n].b = v->loop_verts[i + 1 < b ? i + 1 : a];
            n++;
        }
    }
    qsort(e, n, sizeof *e, cmp_dedge);
    int ok = 1;
    for (uint32_t i = 0; i < n && ok; i++) {
        if (i + 1 < n && !cmp_dedge(&e[i], &e[i + 1])) ok = 0; /* directed edge twice */
        dedge rev = {e[i].b, e[i].a};
        if (!bsearch(&rev, e, n, sizeof *e, cmp_dedge)) ok = 0;
    }
    free(e);
    return ok;
}

/* A sphere with radial noise: no two neighbours coplanar. */
static inline fct_mesh *noisy_sphere(uint32_t st, uint32_t sl, double noise, uint64_t seed)
{
    fct_mesh *m = NULL;
    if (fct_gen_sphere(&m, 1.0, st, sl)) return NULL;
    uint64_t s = seed;
    for (uint32_t v = 0; v < m->n_vertices; v++) {
        double f = 1.0 + noise * (fct_rand_unit(&s) - 0.5);
        for (int k = 0; k < 3; k++) m->positions[3 * v + k] *= f;
    }
    return m;
}

#endif
