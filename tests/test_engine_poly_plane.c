/* Plane fitting (engine/poly_plane.c): every plane is the total least
 * squares plane of its region's boundary vertices. */
#include "facet_engine.h"
#include "fct_test.h"
#include "poly_test_util.h"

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
                double res =
                    hypot(hypot(Cn[0] - lam * pl[0], Cn[1] - lam * pl[1]), Cn[2] - lam * pl[2]);
                double l0, l1;
                sym3_low_eigs(C, &l0, &l1);
                int determined = l1 - l0 > 1e-6 * tr;
                int ok = fabs(n2 - 1) < 1e-14 &&
                         fabs(pl[0] * c[0] + pl[1] * c[1] + pl[2] * c[2] + pl[3]) < 1e-12 &&
                         pl[0] * mn[0] + pl[1] * mn[1] + pl[2] * mn[2] > 0 &&
                         (!determined || (res <= 1e-9 * tr && lam <= l0 + 1e-9 * tr));
                if (!ok && bad++ < 3)
                    CHECK_MSG(ok,
                              "bumpy %d eps %g region %u (%u points): |n|^2-1 %g, n.c+d %g, "
                              "residual %g, n'Cn %.17g vs lambda0 %.17g, trace %g",
                              bumpy, eps[ie], g, b - a, n2 - 1,
                              pl[0] * c[0] + pl[1] * c[1] + pl[2] * c[2] + pl[3], res, lam, l0, tr);
                if (determined && b - a == 3) n_three++;
                if (determined && b - a > 3) n_more++;
            }
            CHECK_EQ_INT(bad, 0);
            CHECK_MSG(n_more > 20, "only %u regions of 4+ points checked", n_more);
            if (ie == 0 && bumpy) CHECK_MSG(n_three > 0, "no three-point region checked");
            run_free(&r);
        }
}

FCT_TESTS(TEST(test_planes_are_tls))
