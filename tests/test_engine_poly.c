/* Polygonization (engine/poly_*.c): the properties of the whole
 * polygonization, on generated meshes. */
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

static int run_poly(run *r, fct_mesh *m, const fct_poly_opts *o)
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

static void run_free(run *r)
{
    fct_poly_free(r->p);
    fct_halfedge_free(r->he);
    fct_mesh_free(r->m);
    memset(r, 0, sizeof *r);
}

static fct_poly_opts opts_eps(double eps)
{
    fct_poly_opts o;
    fct_poly_opts_default(&o);
    o.eps = eps;
    return o;
}

/* Every triangle in exactly one region, region arrays consistent. */
static void check_partition(const run *r)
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

static int cmp_dedge(const void *x, const void *y)
{
    const dedge *p = x, *q = y;
    if (p->a != q->a) return p->a < q->a ? -1 : 1;
    if (p->b != q->b) return p->b < q->b ? -1 : 1;
    return 0;
}

/* Closed output: every directed loop edge appears once and its reverse once. */
static int output_closed(const fct_poly_view *v)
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

/* A cube [-1,1]^3 whose sides are split into many triangles by interior
 * points only (centre fan, then repeated 1-to-3 splits at centroids), so its
 * twelve edges stay unsplit: the polygonization must give back the cube. */
static fct_mesh *cube_interior_split(int levels)
{
    uint32_t per_side = 4;
    for (int k = 0; k < levels; k++) per_side *= 3;
    uint32_t nt_max = 6 * per_side, nv_max = 8 + 6 * (1 + per_side);
    double *pos = malloc(3 * nv_max * sizeof *pos);
    uint32_t *tri = malloc(3 * nt_max * sizeof *tri), nv = 0, nt = 0;
    for (uint32_t c = 0; c < 8; c++) {
        pos[3 * nv] = c & 1 ? 1 : -1;
        pos[3 * nv + 1] = c & 2 ? 1 : -1;
        pos[3 * nv + 2] = c & 4 ? 1 : -1;
        nv++;
    }
    for (int a = 0; a < 3; a++)
        for (int sg = 0; sg < 2; sg++) {
            int u = (a + 1) % 3, v = (a + 2) % 3;
            /* corners of the side, counter-clockwise seen from outside */
            uint32_t q[4];
            const int du[4] = {0, 1, 1, 0}, dv[4] = {0, 0, 1, 1};
            for (int c = 0; c < 4; c++) {
                int bits[3];
                bits[a] = sg;
                bits[u] = du[c];
                bits[v] = dv[c];
                q[c] = (uint32_t)(bits[0] | bits[1] << 1 | bits[2] << 2);
            }
            /* u x v points along +a: keep for the + side, reverse for - */
            if (!sg) {
                uint32_t t = q[1];
                q[1] = q[3];
                q[3] = t;
            }
            uint32_t ctr = nv++;
            for (int k = 0; k < 3; k++) pos[3 * ctr + k] = 0;
            pos[3 * ctr + a] = sg ? 1 : -1;
            uint32_t start = nt;
            for (int c = 0; c < 4; c++) {
                uint32_t *t = tri + 3 * nt++;
                t[0] = ctr, t[1] = q[c], t[2] = q[(c + 1) % 4];
            }
            for (int l = 0; l < levels; l++) {
                uint32_t end = nt;
                for (uint32_t i = start; i < end; i++) {
                    uint32_t A = tri[3 * i], B = tri[3 * i + 1], C = tri[3 * i + 2];
                    uint32_t g = nv++;
                    for (int k = 0; k < 3; k++)
                        pos[3 * g + k] = (pos[3 * A + k] + pos[3 * B + k] + pos[3 * C + k]) / 3;
                    tri[3 * i + 2] = g;
                    uint32_t *t = tri + 3 * nt++;
                    t[0] = B, t[1] = C, t[2] = g;
                    t = tri + 3 * nt++;
                    t[0] = C, t[1] = A, t[2] = g;
                }
            }
        }
    fct_mesh *m = NULL;
    fct_mesh_new_copy(&m, nv, pos, nt, NULL, tri, NULL);
    free(pos);
    free(tri);
    return m;
}

static void test_cube_interior_split(void)
{
    for (int rot = 0; rot < 2; rot++) {
        fct_mesh *m = cube_interior_split(3);
        CHECK(m != NULL);
        double a_in, v_in;
        fct_mesh_area_volume(&a_in, &v_in, m);
        CHECK_NEAR(v_in, 8, 1e-12); /* outward orientation */
        double R[9];
        const double axis[3] = {-0.2, 0.9, 0.4}, t[3] = {3, 2, 1};
        fct_rotation_axis_angle(R, axis, 1.1);
        if (rot) fct_mesh_transform(m, R, 1.0, t);
        run r;
        fct_poly_opts o = opts_eps(rot ? 0.9999 : 1.0);
        CHECK_EQ_INT(run_poly(&r, m, &o), 0);
        CHECK_EQ_INT(r.rep.n_polygons, 6);
        CHECK_EQ_INT(r.rep.v_out, 8);
        CHECK_EQ_INT(r.rep.polygon_space, 24);
        CHECK_NEAR(r.rep.area_out, 24, 1e-9);
        CHECK_NEAR(r.rep.volume_out, 8, 1e-9);
        CHECK(r.rep.plane_dist_max < 1e-12);
        for (uint32_t i = 0; i < 8; i++) {
            double x[3] = {r.v.vertex_source[i] & 1 ? 1 : -1, r.v.vertex_source[i] & 2 ? 1 : -1,
                           r.v.vertex_source[i] & 4 ? 1 : -1};
            if (rot) {
                double y[3];
                for (int k = 0; k < 3; k++)
                    y[k] = R[3 * k] * x[0] + R[3 * k + 1] * x[1] + R[3 * k + 2] * x[2] + t[k];
                memcpy(x, y, sizeof x);
            }
            for (int k = 0; k < 3; k++) CHECK_NEAR(r.v.vertices[3 * i + k], x[k], 1e-12);
        }
        check_partition(&r);
        CHECK(output_closed(&r.v));
        run_free(&r);
    }
}

/* Scale must not matter: at 1e90 the cross products' squares overflow and
 * at 1e-90 they underflow, yet areas (1e180 / 1e-180) and volumes are
 * representable; the triangles must not count as degenerate. */
static void test_extreme_scales(void)
{
    const double scales[2] = {1e90, 1e-90};
    for (int i = 0; i < 2; i++) {
        fct_mesh *m = NULL;
        CHECK_EQ_INT(fct_gen_box(&m, 1, 2, 3, 3), 0);
        fct_mesh_transform(m, NULL, scales[i], NULL);
        double a, v, s2 = scales[i] * scales[i];
        fct_mesh_area_volume(&a, &v, m);
        CHECK_MSG(fabs(a / s2 - 22) < 1e-9, "scale %g: area %g", scales[i], a);
        CHECK_MSG(fabs(v / (s2 * scales[i]) - 6) < 1e-9, "scale %g: volume %g", scales[i], v);
        run r;
        fct_poly_opts o = opts_eps(0.999);
        CHECK_EQ_INT(run_poly(&r, m, &o), 0);
        CHECK_EQ_INT(r.rep.n_polygons, 6);
        CHECK_MSG(fabs(r.rep.area_in / s2 - 22) < 1e-9, "scale %g: area_in %g", scales[i], r.rep.area_in);
        CHECK_MSG(fabs(r.rep.area_out / s2 - 22) < 1e-9, "scale %g: area_out %g", scales[i], r.rep.area_out);
        for (uint32_t k = 0; k < 4 * r.v.n_regions; k++) CHECK(isfinite(r.v.plane[k]));
        fct_poly_free(r.p);
        fct_halfedge_free(r.he);
        fct_mesh_free(m);
    }
}

static void test_cube_subdivided(void)
{
    for (int rot = 0; rot < 2; rot++) {
        fct_mesh *m = NULL;
        CHECK_EQ_INT(fct_gen_box(&m, 2, 3, 4, 9), 0);
        double R[9];
        const double axis[3] = {0.3, -0.7, 0.5}, t[3] = {10.5, -3.25, 7};
        fct_rotation_axis_angle(R, axis, 0.81);
        if (rot) fct_mesh_transform(m, R, 1.0, t);
        double a_in, v_in;
        fct_mesh_area_volume(&a_in, &v_in, m);
        run r;
        fct_poly_opts o = opts_eps(rot ? 0.999 : 1.0);
        CHECK_EQ_INT(run_poly(&r, m, &o), 0);
        CHECK_EQ_INT(r.rep.n_polygons, 6);
        CHECK_EQ_INT(r.v.n_regions, 6);
        /* Boundary vertices: 8 corners and the n - 1 = 8 split points on
         * each of the 12 edges (the paper keeps every boundary vertex). */
        CHECK_EQ_INT(r.rep.v_out, 8 + 12 * 8);
        CHECK_EQ_INT(r.rep.polygon_space, 6 * 4 * 9);
        CHECK_EQ_INT(r.rep.n_holes, 0);
        CHECK_NEAR(r.rep.area_out, a_in, 1e-9);
        CHECK_NEAR(r.rep.volume_out, v_in, 1e-9);
        CHECK_NEAR(r.rep.area_out, 2 * (6 + 12 + 8), 1e-9);
        CHECK_NEAR(r.rep.volume_out, 24, 1e-9);
        CHECK(r.rep.plane_dist_max < 1e-12);
        CHECK(r.rep.input_closed);
        /* Planes: axis-aligned normals at the half sizes (rotated). */
        const double half[3] = {1, 1.5, 2};
        int found = 0;
        for (uint32_t g = 0; g < 6; g++) {
            const double *pl = r.v.plane + 4 * g;
            for (int ax = 0; ax < 3; ax++)
                for (int s = -1; s <= 1; s += 2) {
                    double n[3] = {0, 0, 0};
                    n[ax] = s;
                    double d = -half[ax];
                    if (rot) {
                        double rn[3];
                        for (int k = 0; k < 3; k++)
                            rn[k] = R[3 * k] * n[0] + R[3 * k + 1] * n[1] + R[3 * k + 2] * n[2];
                        d -= rn[0] * t[0] + rn[1] * t[1] + rn[2] * t[2];
                        memcpy(n, rn, sizeof n);
                    }
                    if (fabs(pl[0] - n[0]) < 1e-12 && fabs(pl[1] - n[1]) < 1e-12 &&
                        fabs(pl[2] - n[2]) < 1e-12 && fabs(pl[3] - d) < 1e-9)
                        found++;
                }
        }
        CHECK_EQ_INT(found, 6);
        if (!rot) /* exact planes when axis-aligned */
            for (uint32_t g = 0; g < 6; g++) {
                const double *pl = r.v.plane + 4 * g;
                int exact = 0;
                for (int k = 0; k < 3; k++) exact += pl[k] == 1.0 || pl[k] == -1.0;
                CHECK_EQ_INT(exact, 1);
            }
        check_partition(&r);
        CHECK(output_closed(&r.v));
        run_free(&r);
    }
}

/* A sphere with radial noise: no two neighbours coplanar. */
static fct_mesh *noisy_sphere(uint32_t st, uint32_t sl, double noise, uint64_t seed)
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

static void test_eps1_keeps_every_triangle(void)
{
    fct_mesh *m = noisy_sphere(10, 16, 0.05, 7);
    CHECK(m != NULL);
    uint32_t nv = m->n_vertices, nt = m->n_triangles;
    double *pos = malloc(3 * nv * sizeof *pos);
    memcpy(pos, m->positions, 3 * nv * sizeof *pos);
    run r;
    fct_poly_opts o = opts_eps(1.0);
    CHECK_EQ_INT(run_poly(&r, m, &o), 0);
    CHECK_EQ_INT(r.rep.n_polygons, nt);
    CHECK_EQ_INT(r.rep.v_out, nv);
    CHECK_EQ_INT(r.rep.polygon_space, 3 * nt);
    CHECK_NEAR(r.rep.compression, 1.0, 1e-15);
    double maxd = 0;
    int src_ok = 1;
    for (uint32_t i = 0; i < r.v.n_vertices; i++) {
        if (r.v.vertex_source[i] != i) src_ok = 0;
        for (int k = 0; k < 3; k++) {
            double d = fabs(r.v.vertices[3 * i + k] - pos[3 * i + k]);
            if (d > maxd) maxd = d;
        }
    }
    CHECK(src_ok);
    CHECK_MSG(maxd < 1e-12, "moved %g", maxd);
    CHECK_NEAR(r.rep.dA_pct, 0, 1e-9);
    CHECK_NEAR(r.rep.dV_pct, 0, 1e-9);
    check_partition(&r);
    CHECK(output_closed(&r.v));
    run_free(&r);
    free(pos);
}

static void test_closed_output_and_invariance(void)
{
    const double eps[3] = {0.985, 0.945, 0.905};
    for (int e = 0; e < 3; e++) {
        uint32_t counts[3][5];
        for (int tr = 0; tr < 3; tr++) {
            fct_mesh *m = noisy_sphere(24, 40, 0.02, 11);
            double R[9];
            const double axis[3] = {1, 2, 3}, t[3] = {-100, 40, 3};
            fct_rotation_axis_angle(R, axis, 2.2);
            if (tr == 1) fct_mesh_transform(m, R, 1.0, t);
            if (tr == 2) fct_mesh_transform(m, NULL, 1000.0, t);
            run r;
            fct_poly_opts o = opts_eps(eps[e]);
            CHECK_EQ_INT(run_poly(&r, m, &o), 0);
            counts[tr][0] = r.rep.n_polygons;
            counts[tr][1] = r.rep.v_out;
            counts[tr][2] = r.rep.polygon_space;
            counts[tr][3] = r.rep.n_loops;
            counts[tr][4] = r.rep.region_max;
            check_partition(&r);
            CHECK(output_closed(&r.v));
            CHECK_MSG(r.rep.n_polygons < r.rep.f_in / 2, "%u of %u", r.rep.n_polygons, r.rep.f_in);
            CHECK(fabs(r.rep.dA_pct) < 5 && fabs(r.rep.dV_pct) < 10);
            run_free(&r);
        }
        for (int tr = 1; tr < 3; tr++)
            for (int k = 0; k < 5; k++) CHECK_EQ_INT(counts[tr][k], counts[0][k]);
    }
}

static void test_every_loop_edge_is_a_region_border(void)
{
    /* Loops consist of input edges between different regions (or borders):
     * the vertex pair of each loop edge must be an edge of a triangle of the
     * loop's region whose twin is elsewhere. */
    fct_mesh *m = noisy_sphere(16, 24, 0.03, 5);
    run r;
    fct_poly_opts o = opts_eps(0.97);
    CHECK_EQ_INT(run_poly(&r, m, &o), 0);
    const uint32_t *tw = fct_halfedge_twins(r.he);
    int bad = 0;
    uint32_t n_border = 0;
    for (uint32_t h = 0; h < 3 * m->n_triangles; h++) {
        uint32_t g = r.v.tri_region[h / 3];
        if (tw[h] == FCT_NONE || r.v.tri_region[tw[h] / 3] != g) n_border++;
    }
    CHECK_EQ_INT(n_border, r.v.polygon_space);
    for (uint32_t g = 0; g < r.v.n_regions; g++)
        for (uint32_t l = r.v.region_loops[g]; l < r.v.region_loops[g + 1]; l++) {
            uint32_t a = r.v.loop_offsets[l], b = r.v.loop_offsets[l + 1];
            if (b - a < 3) bad++;
        }
    CHECK_EQ_INT(bad, 0);
    run_free(&r);
}

static void test_plate_hole(void)
{
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_gen_plate_hole(&m, 10, 0.4), 0);
    run r;
    fct_poly_opts o = opts_eps(0.985);
    CHECK_EQ_INT(run_poly(&r, m, &o), 0);
    CHECK_EQ_INT(r.rep.n_polygons, 1);
    CHECK_EQ_INT(r.rep.n_loops, 2);
    CHECK_EQ_INT(r.rep.n_holes, 1);
    /* Outer loop 40 edges, hole 16 edges: 56 boundary vertices. */
    CHECK_EQ_INT(r.rep.polygon_space, 40 + 16);
    CHECK_EQ_INT(r.v.loop_offsets[1] - r.v.loop_offsets[0], 40); /* outer first */
    CHECK_NEAR(r.rep.area_out, 4 - 0.64, 1e-12);
    CHECK_NEAR(r.v.poly_area[0], 4 - 0.64, 1e-12);
    CHECK(isnan(r.rep.volume_out) && !r.rep.input_closed);
    CHECK_NEAR(fabs(r.v.plane[2]), 1.0, 1e-15);
    check_partition(&r);
    run_free(&r);
}

static void test_plate_bump(void)
{
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_gen_plate_bump(&m, 20, 0.5, 0.4), 0);
    run r;
    fct_poly_opts o = opts_eps(0.985);
    CHECK_EQ_INT(run_poly(&r, m, &o), 0);
    /* The flat part around the bump is one region with a hole. */
    uint32_t g0 = r.v.tri_region[0];
    CHECK(r.v.region_loops[g0 + 1] - r.v.region_loops[g0] >= 2);
    CHECK(r.rep.n_holes >= 1);
    CHECK(r.rep.n_polygons > 2);
    check_partition(&r);
    run_free(&r);
}

/* n x n grid of unit cells at z = 0 with the listed cells left out. */
static fct_mesh *grid_without(uint32_t n, const uint32_t *skip, uint32_t n_skip)
{
    uint32_t L = n + 1;
    double *pos = malloc(3 * L * L * sizeof *pos);
    uint32_t *idx = malloc(6 * n * n * sizeof *idx), nt = 0;
    for (uint32_t i = 0; i < L; i++)
        for (uint32_t j = 0; j < L; j++) {
            pos[3 * (i * L + j)] = i;
            pos[3 * (i * L + j) + 1] = j;
            pos[3 * (i * L + j) + 2] = 0;
        }
    for (uint32_t i = 0; i < n; i++)
        for (uint32_t j = 0; j < n; j++) {
            int sk = 0;
            for (uint32_t s = 0; s < n_skip; s++) sk |= skip[s] == i * n + j;
            if (sk) continue;
            uint32_t a = i * L + j, b = (i + 1) * L + j, c = (i + 1) * L + j + 1, d = i * L + j + 1;
            uint32_t q[6] = {a, b, c, a, c, d};
            memcpy(idx + 3 * nt, q, sizeof q);
            nt += 2;
        }
    fct_mesh *m = NULL;
    fct_mesh_new_copy(&m, L * L, pos, nt, NULL, idx, NULL);
    free(pos);
    free(idx);
    return m;
}

static void test_pinched_boundary(void)
{
    /* 3x3 cells, centre (4) and corner (0) removed: the hole touches the
     * outer boundary at grid vertex (1,1). */
    const uint32_t skip[2] = {0, 4};
    fct_mesh *m = grid_without(3, skip, 2);
    run r;
    fct_poly_opts o = opts_eps(1.0);
    CHECK_EQ_INT(run_poly(&r, m, &o), 0);
    CHECK_EQ_INT(r.rep.n_polygons, 1);
    CHECK_EQ_INT(r.rep.polygon_space, 16); /* 12 outer edges + 4 hole edges, each once */
    CHECK_EQ_INT(r.rep.v_out, 15);         /* every used vertex is on the boundary */
    CHECK_NEAR(r.rep.area_out, 7.0, 1e-12);
    /* The pinch vertex (1,1) = input 5 is visited twice over all loops. */
    uint32_t visits = 0;
    for (uint32_t i = 0; i < r.v.polygon_space; i++)
        visits += r.v.vertex_source[r.v.loop_verts[i]] == 5;
    CHECK_EQ_INT(visits, 2);
    check_partition(&r);
    run_free(&r);

    /* Two cells touching at a corner only: two regions, two loops. */
    const uint32_t skip2[2] = {1, 2};
    m = grid_without(2, skip2, 2);
    CHECK_EQ_INT(run_poly(&r, m, &o), 0);
    CHECK_EQ_INT(r.rep.n_polygons, 2);
    CHECK_EQ_INT(r.rep.polygon_space, 8);
    CHECK_EQ_INT(r.rep.v_out, 7);
    run_free(&r);
}

static void test_open_and_nonmanifold(void)
{
    /* A fin: three triangles on one edge, plus a misoriented neighbour. */
    const double pos[] = {0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, -1, 0, 0.5, 0, 1, 1.5, 1, 0};
    const uint32_t idx[] = {0, 1, 2, 1, 0, 3, 0, 1, 4, 1, 2, 5};
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 6, pos, 4, NULL, idx, NULL), 0);
    run r;
    CHECK_EQ_INT(run_poly(&r, m, NULL), 0);
    check_partition(&r);
    CHECK(r.rep.n_polygons >= 1 && r.rep.n_polygons <= 4);
    CHECK(isnan(r.rep.volume_out));
    CHECK(r.rep.area_out > 0);
    run_free(&r);

    /* No border edge, yet not closed: two tetrahedra sharing an edge (four
     * half-edges on it), and a tetrahedron with one face flipped (its three
     * edges misoriented).  Either way some half-edge has no twin, so the
     * volume is not defined. */
    const double tpos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1};
    const uint32_t two[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3,
                            0, 4, 1, 0, 1, 5, 0, 5, 4, 1, 4, 5};
    const uint32_t flip[] = {0, 1, 2, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    struct {
        const uint32_t *idx;
        uint32_t nt, nonmanifold, misoriented;
    } cut[] = {{two, 8, 1, 0}, {flip, 4, 0, 3}};
    for (int c = 0; c < 2; c++) {
        CHECK_EQ_INT(fct_mesh_new_copy(&m, 6, tpos, cut[c].nt, NULL, cut[c].idx, NULL), 0);
        CHECK_EQ_INT(run_poly(&r, m, NULL), 0);
        fct_halfedge_counts hc;
        fct_halfedge_counts_get(&hc, r.he);
        CHECK_EQ_INT(hc.border_edges, 0);
        CHECK_EQ_INT(hc.nonmanifold_edges, cut[c].nonmanifold);
        CHECK_EQ_INT(hc.misoriented_edges, cut[c].misoriented);
        CHECK(!r.rep.input_closed && isnan(r.rep.volume_out));
        check_partition(&r);
        run_free(&r);
    }

    /* Open cylinder-like: a torus is closed; the plate is open. */
    CHECK_EQ_INT(fct_gen_plate_hole(&m, 4, 0), 0);
    CHECK_EQ_INT(run_poly(&r, m, NULL), 0);
    CHECK_EQ_INT(r.rep.n_polygons, 1);
    CHECK_EQ_INT(r.rep.polygon_space, 16);
    CHECK_EQ_INT(r.rep.v_out, 16);
    run_free(&r);
}

static void test_degenerate_triangles(void)
{
    /* A flat square split into two triangles plus a zero-area sliver on a
     * border edge: the sliver joins the square's region. */
    const double pos[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0, 0};
    const uint32_t idx[] = {0, 4, 2, 4, 1, 2, 2, 3, 0, 0, 1, 4};
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 5, pos, 4, NULL, idx, NULL), 0);
    run r;
    CHECK_EQ_INT(run_poly(&r, m, NULL), 0);
    CHECK_EQ_INT(r.v.n_regions, 1);
    CHECK_NEAR(r.rep.area_out, 1.0, 1e-15);
    check_partition(&r);
    run_free(&r);
    /* Only a degenerate triangle: one region, no error. */
    const double pos2[] = {0, 0, 0, 1, 0, 0, 2, 0, 0};
    const uint32_t idx2[] = {0, 1, 2};
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 3, pos2, 1, NULL, idx2, NULL), 0);
    CHECK_EQ_INT(run_poly(&r, m, NULL), 0);
    CHECK_EQ_INT(r.v.n_regions, 1);
    CHECK(isfinite(r.v.plane[0]) && isfinite(r.v.plane[3]));
    run_free(&r);
}

/* Largest angle (cosine) between a triangle's normal and its region's
 * normal, and whether every triangle passes the base-face test. */
static void region_spread(const run *r, double eps, double *min_cos_mean, int *base_ok)
{
    const fct_mesh *m = r->m;
    double mc = 1.0;
    int ok = 1;
    for (uint32_t t = 0; t < m->n_triangles; t++) {
        double n[3], nb[3];
        for (int w = 0; w < 2; w++) {
            uint32_t tt = w ? r->v.region_base[r->v.tri_region[t]] : t;
            const double *a = m->positions + 3 * m->triangles[3 * tt];
            const double *b = m->positions + 3 * m->triangles[3 * tt + 1];
            const double *c = m->positions + 3 * m->triangles[3 * tt + 2];
            double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
            double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
            double *o = w ? nb : n;
            o[0] = u[1] * v[2] - u[2] * v[1];
            o[1] = u[2] * v[0] - u[0] * v[2];
            o[2] = u[0] * v[1] - u[1] * v[0];
            double l = sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
            for (int k = 0; k < 3; k++) o[k] /= l;
        }
        const double *rn = r->v.normal + 3 * r->v.tri_region[t];
        double d = n[0] * rn[0] + n[1] * rn[1] + n[2] * rn[2];
        if (d < mc) mc = d;
        if (n[0] * nb[0] + n[1] * nb[1] + n[2] * nb[2] < eps) ok = 0;
    }
    *min_cos_mean = mc;
    *base_ok = ok;
}

static void test_base_vs_mean_rule(void)
{
    double eps = 0.985;
    run a, b;
    fct_poly_opts o = opts_eps(eps);
    CHECK_EQ_INT(run_poly(&a, noisy_sphere(40, 80, 0.0, 1), &o), 0);
    o.rule = FCT_GROW_MEAN;
    CHECK_EQ_INT(run_poly(&b, noisy_sphere(40, 80, 0.0, 1), &o), 0);
    double ca, cb;
    int oka, okb;
    region_spread(&a, eps, &ca, &oka);
    region_spread(&b, eps, &cb, &okb);
    CHECK(oka);  /* base rule: every triangle within acos(eps) of its base */
    CHECK(!okb); /* mean rule: the reference drifts away from the base face */
    CHECK(a.rep.n_polygons != b.rep.n_polygons);
    check_partition(&b);
    CHECK(output_closed(&b.v));
    run_free(&a);
    run_free(&b);
}

static void test_lsq_flatter_than_average(void)
{
    run a, b;
    fct_poly_opts o = opts_eps(0.945);
    CHECK_EQ_INT(run_poly(&a, noisy_sphere(30, 50, 0.02, 3), &o), 0);
    o.place = FCT_PLACE_LSQ;
    o.lsq_weight = 0.01;
    CHECK_EQ_INT(run_poly(&b, noisy_sphere(30, 50, 0.02, 3), &o), 0);
    CHECK_EQ_INT(a.rep.n_polygons, b.rep.n_polygons);
    CHECK_MSG(b.rep.plane_dist_mean < a.rep.plane_dist_mean, "lsq %g vs average %g",
              b.rep.plane_dist_mean, a.rep.plane_dist_mean);
    CHECK_MSG(b.rep.plane_dist_max < a.rep.plane_dist_max, "lsq %g vs average %g",
              b.rep.plane_dist_max, a.rep.plane_dist_max);
    run_free(&a);
    run_free(&b);
}

static void test_distance_bound(void)
{
    /* A cylinder side at eps = 0 merges into one region without a bound;
     * with dist the regions stay within dist of their planes. */
    run a, b;
    fct_mesh *m = NULL;
    fct_poly_opts o = opts_eps(0.5);
    CHECK_EQ_INT(fct_gen_cylinder(&m, 1, 2, 64, 4), 0);
    CHECK_EQ_INT(run_poly(&a, m, &o), 0);
    o.dist = 0.01;
    CHECK_EQ_INT(fct_gen_cylinder(&m, 1, 2, 64, 4), 0);
    CHECK_EQ_INT(run_poly(&b, m, &o), 0);
    CHECK(b.rep.n_polygons > a.rep.n_polygons);
    CHECK(b.rep.plane_dist_max < a.rep.plane_dist_max);
    CHECK(b.rep.plane_dist_max < 0.03);
    check_partition(&b);
    CHECK(output_closed(&b.v));
    run_free(&a);
    run_free(&b);
    /* Relative: a fraction of the bounding-box diagonal (sqrt(12) here). */
    o.dist = 0.01 / sqrt(12.0);
    o.dist_relative = 1;
    CHECK_EQ_INT(fct_gen_cylinder(&m, 1, 2, 64, 4), 0);
    CHECK_EQ_INT(run_poly(&a, m, &o), 0);
    CHECK_NEAR(a.rep.dist, 0.01, 1e-12);
    run_free(&a);
}

static void test_smoothing_resists_noise(void)
{
    /* A noisy flat plate: without filtering the noise splits it; filtered
     * normals let it grow into far fewer polygons. */
    run a, b;
    fct_mesh *m = NULL;
    fct_poly_opts o = opts_eps(0.995);
    for (int k = 0; k < 2; k++) {
        CHECK_EQ_INT(fct_gen_plate_hole(&m, 30, 0), 0);
        uint64_t s = 99;
        for (uint32_t v = 0; v < m->n_vertices; v++)
            m->positions[3 * v + 2] = 0.004 * (fct_rand_unit(&s) - 0.5);
        o.smooth_normals = k ? 5 : 0;
        CHECK_EQ_INT(run_poly(k ? &b : &a, m, &o), 0);
    }
    CHECK_MSG(b.rep.n_polygons * 4 < a.rep.n_polygons, "%u vs %u", b.rep.n_polygons,
              a.rep.n_polygons);
    check_partition(&b);
    run_free(&a);
    run_free(&b);
}

/* The smallest eigenvalue of a symmetric 3x3 (upper triangle of C) and the
 * middle one, in closed form (Smith's trigonometric solution): independent of
 * the engine's iteration and Jacobi code. */
static void sym3_low_eigs(const double C[9], double *l0, double *l1)
{
    double a = C[0], b = C[1], c = C[2], d = C[4], e = C[5], f = C[8];
    double q = (a + d + f) / 3.0, p1 = b * b + c * c + e * e;
    double p2 = (a - q) * (a - q) + (d - q) * (d - q) + (f - q) * (f - q) + 2 * p1;
    double p = sqrt(p2 / 6.0);
    if (!(p > 0)) {
        *l0 = *l1 = q;
        return;
    }
    double B0 = (a - q) / p, B1 = b / p, B2 = c / p, B4 = (d - q) / p, B5 = e / p, B8 = (f - q) / p;
    double det = B0 * (B4 * B8 - B5 * B5) - B1 * (B1 * B8 - B5 * B2) + B2 * (B1 * B5 - B4 * B2);
    double r = det / 2.0;
    double phi = r <= -1 ? M_PI / 3.0 : r >= 1 ? 0.0 : acos(r) / 3.0;
    double hi = q + 2 * p * cos(phi), lo = q + 2 * p * cos(phi + 2.0 * M_PI / 3.0);
    *l0 = lo;
    *l1 = 3 * q - hi - lo;
}

/* Every plane is the total least squares plane of its region's boundary
 * vertices (input positions): through their centroid, its normal the
 * eigenvector of the smallest eigenvalue of their covariance, facing the
 * region's mean normal.  On curved meshes at several eps, so the engine's
 * three-point, iterative and Jacobi paths are all reached. */
static void test_planes_are_tls(void)
{
    const double eps[3] = {0.985, 0.945, 0.905};
    for (int bumpy = 0; bumpy < 2; bumpy++)
        for (int ie = 0; ie < 3; ie++) {
            fct_mesh *m = NULL;
            CHECK_EQ_INT(fct_gen_sphere(&m, 1.0, 40, 80), 0);
            for (uint32_t i = 0; bumpy && i < m->n_vertices; i++) {
                double *x = m->positions + 3 * (size_t)i;
                double th = atan2(x[1], x[0]), ph = acos(fmax(-1.0, fmin(1.0, x[2])));
                double g = 1.0 + 0.04 * sin(7 * th) * sin(5 * ph) + 0.02 * cos(13 * th + 3 * ph);
                x[0] *= g, x[1] *= g, x[2] *= g;
            }
            run r;
            fct_poly_opts o = opts_eps(eps[ie]);
            CHECK_EQ_INT(run_poly(&r, m, &o), 0);
            const fct_poly_view *v = &r.v;
            uint32_t n_three = 0, n_more = 0, bad = 0;
            for (uint32_t g = 0; g < v->n_regions; g++) {
                uint32_t a = v->loop_offsets[v->region_loops[g]];
                uint32_t b = v->loop_offsets[v->region_loops[g + 1]];
                if (b == a) continue;
                double c[3] = {0, 0, 0}, C[9] = {0};
                for (uint32_t i = a; i < b; i++) {
                    const double *x = m->positions + 3 * (size_t)v->vertex_source[v->loop_verts[i]];
                    for (int k = 0; k < 3; k++) c[k] += x[k] / (b - a);
                }
                for (uint32_t i = a; i < b; i++) {
                    const double *x = m->positions + 3 * (size_t)v->vertex_source[v->loop_verts[i]];
                    double y[3] = {x[0] - c[0], x[1] - c[1], x[2] - c[2]};
                    for (int j = 0; j < 3; j++)
                        for (int k = j; k < 3; k++) C[3 * j + k] += y[j] * y[k];
                }
                double tr = C[0] + C[4] + C[8];
                const double *pl = v->plane + 4 * (size_t)g, *mn = v->normal + 3 * (size_t)g;
                double n2 = pl[0] * pl[0] + pl[1] * pl[1] + pl[2] * pl[2];
                double Cn[3] = {C[0] * pl[0] + C[1] * pl[1] + C[2] * pl[2],
                                C[1] * pl[0] + C[4] * pl[1] + C[5] * pl[2],
                                C[2] * pl[0] + C[5] * pl[1] + C[8] * pl[2]};
                double lam = pl[0] * Cn[0] + pl[1] * Cn[1] + pl[2] * Cn[2];
                double res = hypot(hypot(Cn[0] - lam * pl[0], Cn[1] - lam * pl[1]), Cn[2] - lam * pl[2]);
                double l0, l1;
                sym3_low_eigs(C, &l0, &l1);
                int determined = l1 - l0 > 1e-6 * tr;
                int ok = fabs(n2 - 1) < 1e-14 &&
                         fabs(pl[0] * c[0] + pl[1] * c[1] + pl[2] * c[2] + pl[3]) < 1e-12 &&
                         pl[0] * mn[0] + pl[1] * mn[1] + pl[2] * mn[2] > 0 &&
                         (!determined || (res <= 1e-9 * tr && lam <= l0 + 1e-9 * tr));
                if (!ok && bad++ < 3)
                    CHECK_MSG(ok, "bumpy %d eps %g region %u (%u points): |n|^2-1 %g, n.c+d %g, "
                              "residual %g, n'Cn %.17g vs lambda0 %.17g, trace %g", bumpy, eps[ie], g,
                              b - a, n2 - 1, pl[0] * c[0] + pl[1] * c[1] + pl[2] * c[2] + pl[3], res,
                              lam, l0, tr);
                if (determined && b - a == 3) n_three++;
                if (determined && b - a > 3) n_more++;
            }
            CHECK_EQ_INT(bad, 0);
            CHECK_MSG(n_more > 20, "only %u regions of 4+ points checked", n_more);
            if (ie == 0 && bumpy) CHECK_MSG(n_three > 0, "no three-point region checked");
            run_free(&r);
        }
}

/* Two triangles hinged on a shared edge, the second tilted so the cosine
 * between their normals is just above or just below eps: they form one
 * region exactly when the cosine is at least eps, for positive, zero and
 * negative eps, at unit size and at sizes whose squared cross products
 * leave double's normal range (growth's squared test and its exact
 * fallback), and with the second triangle seeding (order swapped). */
static void test_angle_threshold(void)
{
    const double epss[5] = {0.985, 0.905, 0.3, 0.0, -0.6};
    const double scales[3] = {1.0, 1e-80, 1e80};
    for (int ie = 0; ie < 5; ie++)
        for (int is = 0; is < 3; is++)
            for (int above = 0; above < 2; above++)
                for (int swap = 0; swap < 2; swap++) {
                    double eps = epss[ie];
                    /* 1e-7 in the angle moves the cosine by ~1e-7 sin: far beyond rounding. */
                    double phi = acos(eps) + (above ? -1e-7 : 1e-7);
                    double pos[12] = {0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, -cos(phi), sin(phi)};
                    for (int k = 0; k < 12; k++) pos[k] *= scales[is];
                    uint32_t tri[6] = {0, 1, 2, 1, 0, 3};
                    if (swap) {
                        uint32_t t2[6] = {1, 0, 3, 0, 1, 2};
                        memcpy(tri, t2, sizeof tri);
                    }
                    fct_mesh *m = NULL;
                    CHECK_EQ_INT(fct_mesh_new_copy(&m, 4, pos, 2, NULL, tri, NULL), 0);
                    run r;
                    fct_poly_opts o = opts_eps(eps);
                    CHECK_EQ_INT(run_poly(&r, m, &o), 0);
                    CHECK_MSG(r.rep.n_polygons == (above ? 1u : 2u),
                              "eps %g scale %g cos %s eps (swap %d): %u polygons", eps,
                              scales[is], above ? "above" : "below", swap, r.rep.n_polygons);
                    run_free(&r);
                }
}

/* eps = -1 accepts every neighbour: each connected piece is one region.
 * Exactly opposite normals (a two-sided "pillow", rotated many ways) have a
 * cosine that rounds to a few ulps past -1; the squared test once refused
 * them, and a closed SHREC model came out in 5 regions. */
static void test_eps_minus_one(void)
{
    uint64_t rng = 5;
    int split = 0;
    for (int i = 0; i < 200; i++) {
        double pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
        for (int k = 0; k < 9; k++) pos[k] += 0.5 * (fct_rand_unit(&rng) - 0.5);
        double R[9], ax[3] = {fct_rand_unit(&rng) - 0.5, fct_rand_unit(&rng) - 0.5, 0.3};
        fct_rotation_axis_angle(R, ax, 6.28 * fct_rand_unit(&rng));
        const uint32_t tri[6] = {0, 1, 2, 0, 2, 1};
        fct_mesh *m = NULL;
        CHECK_EQ_INT(fct_mesh_new_copy(&m, 3, pos, 2, NULL, tri, NULL), 0);
        if (!m) continue;
        fct_mesh_transform(m, R, 1.0 + 1000 * fct_rand_unit(&rng), NULL);
        run r;
        fct_poly_opts o = opts_eps(-1.0);
        CHECK_EQ_INT(run_poly(&r, m, &o), 0);
        split += r.v.n_regions != 1;
        run_free(&r);
    }
    CHECK_MSG(split == 0, "%d of 200 pillows split at eps -1", split);
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_gen_torus(&m, 2, 0.5, 24, 12), 0);
    if (m) {
        run r;
        fct_poly_opts o = opts_eps(-1.0);
        CHECK_EQ_INT(run_poly(&r, m, &o), 0);
        CHECK_EQ_INT(r.v.n_regions, 1);
        run_free(&r);
    }
}

static void test_bad_arguments(void)
{
    fct_mesh *m = NULL, *m2 = NULL;
    fct_halfedge *he = NULL;
    fct_polygonization *p = (fct_polygonization *)&m;
    CHECK_EQ_INT(fct_gen_box(&m, 1, 1, 1, 1), 0);
    CHECK_EQ_INT(fct_gen_box(&m2, 1, 1, 1, 1), 0);
    CHECK_EQ_INT(fct_halfedge_new(&he, m), 0);
    fct_poly_opts o = opts_eps(1.5);
    CHECK_EQ_INT(fct_poly_new(&p, m, he, &o), FCT_ERR_INVALID);
    CHECK(p == NULL);
    CHECK_STR_CONTAINS(fct_last_error(), "eps");
    CHECK_EQ_INT(fct_poly_new(&p, m2, he, NULL), FCT_ERR_INVALID);
    o = opts_eps(0.9);
    o.place = FCT_PLACE_LSQ;
    o.lsq_weight = 0;
    CHECK_EQ_INT(fct_poly_new(&p, m, he, &o), FCT_ERR_INVALID);
    /* The report's output struct is checked before it is cleared. */
    o = opts_eps(0.9);
    CHECK_EQ_INT(fct_poly_new(&p, m, he, &o), 0);
    CHECK_EQ_INT(fct_poly_report_get(NULL, p), FCT_ERR_INVALID);
    CHECK_STR_CONTAINS(fct_last_error(), "no output struct");
    fct_poly_free(p);
    /* A NULL or empty prefix leaves the message whole. */
    fct_error_set(FCT_ERR_IO, "base message");
    CHECK_EQ_INT(fct_error_prefix(FCT_ERR_IO, NULL), FCT_ERR_IO);
    CHECK_EQ_INT(fct_error_prefix(FCT_ERR_IO, ""), FCT_ERR_IO);
    CHECK(!strcmp(fct_last_error(), "base message"));
    fct_poly_free(NULL);
    fct_halfedge_free(he);
    fct_mesh_free(m);
    fct_mesh_free(m2);
}

static void test_report_measures(void)
{
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_gen_box(&m, 1, 1, 1, 4), 0);
    run r;
    fct_poly_opts o = opts_eps(0.985);
    o.float_bytes = 8;
    o.int_bytes = 4;
    CHECK_EQ_INT(run_poly(&r, m, &o), 0);
    /* eq. 2 by hand: 8 + 12 * 3 boundary vertices, P_s 6 * 16; input 98
     * vertices, 192 triangles. */
    CHECK_EQ_INT(r.rep.v_in, 98);
    CHECK_EQ_INT(r.rep.f_in, 192);
    CHECK_EQ_INT(r.rep.v_out, 44);
    CHECK_EQ_INT(r.rep.polygon_space, 96);
    CHECK_NEAR(r.rep.compression, (44.0 * 3 * 8 + 96 * 4) / (98.0 * 3 * 8 + 192 * 3 * 4), 1e-15);
    CHECK_EQ_INT(r.rep.region_min, 32);
    CHECK_EQ_INT(r.rep.region_max, 32);
    CHECK_EQ_INT(r.rep.region_median, 32);
    CHECK_NEAR(r.rep.region_mean, 32, 0);
    CHECK(r.rep.t_grow >= 0 && r.rep.t_place >= 0);
    run_free(&r);
}

typedef struct thread_job {
    const fct_mesh *m;
    const fct_halfedge *he;
    double eps;
    fct_polygonization *p;
    int rc;
} thread_job;

static void *thread_run(void *arg)
{
    thread_job *j = arg;
    fct_poly_opts o = opts_eps(j->eps);
    j->rc = fct_poly_new(&j->p, j->m, j->he, &o);
    return NULL;
}

static void test_reentrant_and_deterministic(void)
{
    /* Four threads polygonize one shared mesh at once (two thresholds);
     * each result equals the serial one bit for bit. */
    fct_mesh *m = noisy_sphere(40, 60, 0.02, 21);
    fct_halfedge *he = NULL;
    CHECK_EQ_INT(fct_halfedge_new(&he, m), 0);
    thread_job jobs[4];
    pthread_t th[4];
    for (int i = 0; i < 4; i++) {
        jobs[i] = (thread_job){m, he, i % 2 ? 0.945 : 0.985, NULL, -1};
        CHECK_EQ_INT(pthread_create(&th[i], NULL, thread_run, &jobs[i]), 0);
    }
    for (int i = 0; i < 4; i++) pthread_join(th[i], NULL);
    for (int i = 0; i < 4; i++) {
        CHECK_EQ_INT(jobs[i].rc, 0);
        fct_polygonization *q = NULL;
        fct_poly_opts o = opts_eps(jobs[i].eps);
        CHECK_EQ_INT(fct_poly_new(&q, m, he, &o), 0);
        fct_poly_view a, b;
        fct_poly_view_get(&a, jobs[i].p);
        fct_poly_view_get(&b, q);
        CHECK_EQ_INT(a.n_regions, b.n_regions);
        CHECK_EQ_INT(a.polygon_space, b.polygon_space);
        CHECK_EQ_INT(a.n_vertices, b.n_vertices);
        if (a.n_regions == b.n_regions && a.polygon_space == b.polygon_space &&
            a.n_vertices == b.n_vertices) {
            CHECK(!memcmp(a.tri_region, b.tri_region, a.n_triangles * sizeof *a.tri_region));
            CHECK(!memcmp(a.loop_verts, b.loop_verts, a.polygon_space * sizeof *a.loop_verts));
            CHECK(!memcmp(a.vertices, b.vertices, 3 * a.n_vertices * sizeof *a.vertices));
            CHECK(!memcmp(a.plane, b.plane, 4 * a.n_regions * sizeof *a.plane));
        }
        fct_poly_free(q);
        fct_poly_free(jobs[i].p);
    }
    fct_halfedge_free(he);
    fct_mesh_free(m);
}

FCT_TESTS(TEST(test_reentrant_and_deterministic), TEST(test_cube_interior_split), TEST(test_cube_subdivided), TEST(test_eps1_keeps_every_triangle),
          TEST(test_closed_output_and_invariance), TEST(test_every_loop_edge_is_a_region_border),
          TEST(test_plate_hole), TEST(test_plate_bump), TEST(test_pinched_boundary),
          TEST(test_open_and_nonmanifold), TEST(test_degenerate_triangles),
          TEST(test_base_vs_mean_rule), TEST(test_lsq_flatter_than_average),
          TEST(test_distance_bound), TEST(test_smoothing_resists_noise),
          TEST(test_eps_minus_one), TEST(test_bad_arguments), TEST(test_report_measures), TEST(test_extreme_scales),
          TEST(test_planes_are_tls), TEST(test_angle_threshold))
