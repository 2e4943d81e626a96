/* The whole polygonization (engine/poly.c and its phases together), on
 * generated meshes: shapes given back exactly, closed output, holes, open,
 * non-manifold and degenerate input, extreme scales, bad arguments, and
 * reentrancy. */
#include "facet_engine.h"
#include "fct_test.h"
#include "poly_test_util.h"

#include <malloc.h>
#include <pthread.h>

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
        CHECK_MSG(fabs(r.rep.area_in / s2 - 22) < 1e-9, "scale %g: area_in %g", scales[i],
                  r.rep.area_in);
        CHECK_MSG(fabs(r.rep.area_out / s2 - 22) < 1e-9, "scale %g: area_out %g", scales[i],
                  r.rep.area_out);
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
    const uint32_t two[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3, 0, 4, 1, 0, 1, 5, 0, 5, 4, 1, 4, 5};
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

/* A process that keeps freed memory in its heap (as facetdb does) can
 * polygonize a large mesh again and again without its resident set growing:
 * the allocator's big blocks (util/alloc.c) are plain malloc blocks that
 * glibc reuses for the next one of the same size. */
static long rss_kb(void)
{
    FILE *fp = fopen("/proc/self/status", "r");
    char line[256];
    long kb = -1;
    while (fp && fgets(line, sizeof line, fp))
        if (!strncmp(line, "VmRSS:", 6)) kb = atol(line + 6);
    if (fp) fclose(fp);
    return kb;
}

static void test_repeated_polygonization_reuses_memory(void)
{
    if (getenv("FCT_SANITIZED"))
        FCT_SKIP("sanitizer and valgrind allocators quarantine freed memory");
    if (rss_kb() < 0) FCT_SKIP("no /proc/self/status");
    /* As cli/main.c: freed memory stays in the heap for the next model. */
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_gen_sphere(&m, 1.0, 300, 600), 0); /* 359,400 triangles */
    if (!m) return;
    fct_poly_opts o;
    fct_poly_opts_default(&o);
    long after[6] = {0};
    uint32_t n_poly[6] = {0};
    for (int k = 0; k < 6; k++) {
        fct_halfedge *he = NULL;
        CHECK_EQ_INT(fct_halfedge_new(&he, m), 0);
        if (!he) break;
        fct_polygonization *p = NULL;
        CHECK_EQ_INT(fct_poly_new(&p, m, he, &o), 0);
        fct_mesh *out = NULL;
        if (p) CHECK_EQ_INT(fct_poly_to_mesh(&out, p, FCT_POLYMESH_TRIANGULATE, 0), 0);
        fct_poly_report r;
        if (p && fct_poly_report_get(&r, p) == 0) n_poly[k] = r.n_polygons;
        fct_mesh_free(out);
        fct_poly_free(p);
        fct_halfedge_free(he);
        after[k] = rss_kb();
    }
    for (int k = 1; k < 6; k++) CHECK_EQ_INT(n_poly[k], n_poly[0]);
    /* The first two rounds settle the heap; four more may not add to it
     * beyond a few MB of noise (aligned blocks would add several MB a
     * round on this mesh). */
    long grew = after[5] - after[1];
    CHECK_MSG(grew < 8 * 1024,
              "resident set grew by %ld kB over four repeated polygonizations "
              "(after each: %ld %ld %ld %ld %ld %ld kB)",
              grew, after[0], after[1], after[2], after[3], after[4], after[5]);
    fct_mesh_free(m);
}

FCT_TESTS(TEST(test_repeated_polygonization_reuses_memory), TEST(test_reentrant_and_deterministic),
          TEST(test_cube_interior_split), TEST(test_cube_subdivided),
          TEST(test_eps1_keeps_every_triangle), TEST(test_closed_output_and_invariance),
          TEST(test_plate_hole), TEST(test_plate_bump), TEST(test_pinched_boundary),
          TEST(test_open_and_nonmanifold), TEST(test_degenerate_triangles),
          TEST(test_bad_arguments), TEST(test_extreme_scales))
