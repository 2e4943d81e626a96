/* Phase 3 of the polygonization: one plane per region, by total least
 * squares on the region's boundary vertices (the paper fits the boundary
 * vertices; a region without loops uses the vertices of its triangles).
 *
 * The plane passes through the points' centroid; its normal is the
 * eigenvector of the smallest eigenvalue of the centred covariance (cyclic
 * Jacobi, robust for any symmetric 3x3).  The paper's eq. 1,
 * (A^T A)^-1 A^T B, regresses one coordinate on the other two: it minimises
 * vertical offsets, not distances, and breaks down when the plane is
 * parallel to the regressed axis (a vertical wall for z = ax + by + c).  TLS
 * treats the three axes alike and is rotation invariant.
 *
 * When the two smallest eigenvalues are (nearly) equal the smallest
 * eigenvector is not determined: nearly collinear boundary points (a sliver
 * region), or a boundary that is as far from planar in two directions.  Then
 * the normal is the region's area-weighted mean normal projected onto the
 * span of those two eigenvectors: the plane still contains the points'
 * principal line and faces the way the triangles do.  The normal is finally
 * oriented to agree with the mean normal.  Also puts each region's outer
 * loop (largest |area| projected on the plane) first. */
#include "poly_internal.h"

#include <float.h>
#include <math.h>
#include <string.h>

/* Eigen-decomposition of the symmetric 3x3 matrix A (row-major; only the
 * upper triangle is read) by cyclic Jacobi rotations: eigenvalues ascending
 * in w[0..2], unit eigenvectors as the columns of V (row-major).  Out of
 * line: it is the rare path, and inlined into covariance_normal it would
 * slow the common one. */
static __attribute__((noinline)) void sym3_eigen(const double A[9], double w[3], double V[9])
{
    double a[3][3] = {{A[0], A[1], A[2]}, {A[1], A[4], A[5]}, {A[2], A[5], A[8]}};
    double v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int sweep = 0; sweep < 50; sweep++) {
        if (a[0][1] == 0.0 && a[0][2] == 0.0 && a[1][2] == 0.0) break;
        for (int p = 0; p < 2; p++)
            for (int q = p + 1; q < 3; q++) {
                double apq = a[p][q];
                if (apq == 0.0) continue;
                /* Below rounding against the diagonal: drop it (as in
                 * Numerical Recipes), so sweeps end in a few rounds instead
                 * of chasing round-off; the eigenvector error is ~1e-16. */
                if (fabs(apq) <= 2.0 * DBL_EPSILON * (fabs(a[p][p]) + fabs(a[q][q]))) {
                    a[p][q] = a[q][p] = 0.0;
                    continue;
                }
                double theta = (a[q][q] - a[p][p]) / (2.0 * apq);
                double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
                if (!isfinite(theta)) t = 0.5 / theta; /* huge theta: t ~ 1/(2 theta) */
                double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
                for (int k = 0; k < 3; k++) { /* A <- A J (columns p, q) */
                    double akp = a[k][p], akq = a[k][q];
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for (int k = 0; k < 3; k++) { /* A <- J^T A (rows p, q) */
                    double apk = a[p][k], aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                a[p][q] = a[q][p] = 0.0;
                for (int k = 0; k < 3; k++) {
                    double vkp = v[k][p], vkq = v[k][q];
                    v[k][p] = c * vkp - s * vkq;
                    v[k][q] = s * vkp + c * vkq;
                }
            }
    }
    int idx[3] = {0, 1, 2};
    for (int i = 0; i < 2; i++) /* sort three entries ascending */
        for (int j = 0; j < 2 - i; j++)
            if (a[idx[j]][idx[j]] > a[idx[j + 1]][idx[j + 1]]) {
                int t = idx[j];
                idx[j] = idx[j + 1];
                idx[j + 1] = t;
            }
    for (int i = 0; i < 3; i++) {
        w[i] = a[idx[i]][idx[i]];
        for (int k = 0; k < 3; k++) V[3 * k + i] = v[k][idx[i]];
    }
}

void fcti_plane_basis(double u[3], double v[3], const double n[3])
{
    /* Cross with the axis least aligned with n. */
    double ax[3] = {0, 0, 0};
    double x = fabs(n[0]), y = fabs(n[1]), z = fabs(n[2]);
    ax[x <= y && x <= z ? 0 : (y <= z ? 1 : 2)] = 1.0;
    u[0] = n[1] * ax[2] - n[2] * ax[1];
    u[1] = n[2] * ax[0] - n[0] * ax[2];
    u[2] = n[0] * ax[1] - n[1] * ax[0];
    double l = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    if (!(l > 0)) { /* n is zero: any frame */
        u[0] = 1, u[1] = 0, u[2] = 0;
        v[0] = 0, v[1] = 1, v[2] = 0;
        return;
    }
    u[0] /= l, u[1] /= l, u[2] /= l;
    v[0] = n[1] * u[2] - n[2] * u[1];
    v[1] = n[2] * u[0] - n[0] * u[2];
    v[2] = n[0] * u[1] - n[1] * u[0];
}

/* Accumulate the points of region r: its loop vertices, or its triangles'
 * vertices when it has no loop.  pass 0: sum; pass 1: covariance about c. */
static void region_points(const fct_polygonization *p, uint32_t r, const double *c, double *acc,
                          uint32_t *count)
{
    const double *pos = p->mesh->positions;
    uint32_t l0 = p->region_loops[r], l1 = p->region_loops[r + 1];
    uint32_t a, b;
    const uint32_t *ids;
    if (l1 > l0) {
        ids = p->loop_verts;
        a = p->loop_offsets[l0];
        b = p->loop_offsets[l1];
    } else {
        ids = NULL;
        a = 3 * p->region_tri_offsets[r];
        b = 3 * p->region_tri_offsets[r + 1];
    }
    for (uint32_t i = a; i < b; i++) {
        uint32_t v = ids ? ids[i] : p->mesh->triangles[3 * (size_t)p->region_tris[i / 3] + i % 3];
        const double *x = pos + 3 * (size_t)v;
        if (!c) {
            acc[0] += x[0], acc[1] += x[1], acc[2] += x[2];
        } else {
            double d0 = x[0] - c[0], d1 = x[1] - c[1], d2 = x[2] - c[2];
            acc[0] += d0 * d0, acc[1] += d0 * d1, acc[2] += d0 * d2;
            acc[4] += d1 * d1, acc[5] += d1 * d2, acc[8] += d2 * d2;
        }
    }
    *count = b - a;
}

/* Fast path for the smallest eigenvector of the covariance C (upper
 * triangle): Rayleigh quotient iteration started from the region's mean
 * normal n0.  Each step multiplies by the adjugate of C - rho I, rho the
 * Rayleigh quotient of the current vector: adj(C - rho I) is
 * det(C - rho I) (C - rho I)^-1 without the division, so it stays finite
 * (rank one, along the eigenvector) as rho reaches lambda0, and the error
 * falls cubically: three or four steps (the last one confirming) where
 * plain inverse iteration
 * (rho = 0, error times lambda0 / lambda1 per step) took five to seven on
 * curved meshes and often did not converge in eight.  Fills x and the
 * eigenvalues w (lambda0 as the Rayleigh quotient, lambda1 <= lambda2 of C
 * restricted to the plane) and returns 1; returns 0, for the Jacobi path,
 * when it does not converge in a few steps, lands on a larger eigenvalue, or
 * the eigenvalues are too close to tell apart (nearly collinear points). */
static int fast_normal(const double C[9], const double n0[3], double x[3], double w[3])
{
    double tr = C[0] + C[4] + C[8];
    if (!(tr > 0) || !isfinite(tr) || !(n0[0] != 0 || n0[1] != 0 || n0[2] != 0)) return 0;
    double s = 1.0 / tr;
    double a = C[0] * s, b = C[1] * s, c = C[2] * s, d = C[4] * s, e = C[5] * s, f = C[8] * s;
#define QF(p, q)                                                                                   \
    ((p)[0] * (a * (q)[0] + b * (q)[1] + c * (q)[2]) +                                             \
     (p)[1] * (b * (q)[0] + d * (q)[1] + e * (q)[2]) +                                             \
     (p)[2] * (c * (q)[0] + e * (q)[1] + f * (q)[2]))
    x[0] = n0[0], x[1] = n0[1], x[2] = n0[2];
    int conv = 0;
    for (int it = 0; it < 6 && !conv; it++) {
        double rho = QF(x, x);
        double as = a - rho, ds = d - rho, fs = f - rho;
        double A0 = ds * fs - e * e, A1 = c * e - b * fs, A2 = b * e - c * ds;
        double A4 = as * fs - c * c, A5 = b * c - as * e, A8 = as * ds - b * b;
        double y[3] = {A0 * x[0] + A1 * x[1] + A2 * x[2], A1 * x[0] + A4 * x[1] + A5 * x[2],
                       A2 * x[0] + A5 * x[1] + A8 * x[2]};
        double l2 = y[0] * y[0] + y[1] * y[1] + y[2] * y[2];
        if (!(l2 > 1e-300) || !isfinite(l2)) return 0;
        /* The shifted adjugate's sign follows det(C - rho I): keep the
         * direction of x so the step test below compares like with like. */
        double inv = (y[0] * x[0] + y[1] * x[1] + y[2] * x[2] < 0 ? -1.0 : 1.0) / sqrt(l2);
        y[0] *= inv, y[1] *= inv, y[2] *= inv;
        double dx = y[0] - x[0], dy = y[1] - x[1], dz = y[2] - x[2];
        conv = dx * dx + dy * dy + dz * dz < 1e-28;
        x[0] = y[0], x[1] = y[1], x[2] = y[2];
    }
    if (!conv) return 0;
    double u[3], v[3];
    fcti_plane_basis(u, v, x);
    double l0 = QF(x, x), puu = QF(u, u), puv = QF(u, v), pvv = QF(v, v);
#undef QF
    double mid = 0.5 * (puu + pvv), h = 0.5 * (puu - pvv);
    double rad = sqrt(h * h + puv * puv);
    double l1 = mid - rad, l2 = mid + rad;
    if (l0 > l1 || l1 * l2 < 1e-6) return 0;
    w[0] = l0 * tr, w[1] = l1 * tr, w[2] = l2 * tr;
    return 1;
}

/* Three boundary points (a one-triangle region, the commonest region on
 * finely curved meshes: over half of them on the CGAL dragon at 0.985) lie
 * on one plane exactly, so the smallest eigenvector of their covariance is
 * their cross product's direction: computed directly, with no covariance or
 * iteration.  Fills x (unit, not yet oriented) and returns 1; returns 0 for
 * the general path when the points are nearly collinear, where the
 * eigenvector is ill-determined and the general path's rule (the mean
 * normal within the principal span) applies.  For three points centred on c
 * the covariance's two nonzero eigenvalues have product |cross|^2 / 3 and
 * sum T (the squared distances to c), so lambda1 / lambda2 >= D / T^2 and
 * the test below keeps this path far from the general path's 1e-9 cut. */
static int three_point_normal(const double *a, const double *b, const double *e, const double c[3],
                              double x[3])
{
    double T = 0.0;
    for (int k = 0; k < 3; k++) {
        double da = a[k] - c[k], db = b[k] - c[k], de = e[k] - c[k];
        T += da * da + db * db + de * de;
    }
    /* D and T^2 are fourth powers of the size: in units of a power of two
     * near it (exact, so x keeps its bits) they stay in range at every
     * scale the readers accept (FCT_COORD_MAX, FCT_EXTENT_MIN). */
    double sc = 1.0;
    if (T > 0 && isfinite(T) && !(T >= 1e-140 && T <= 1e140)) { /* rare: no cost in range */
        sc = fct_pow2_scale(T, 2);
        T *= sc * sc;
    }
    double u[3] = {(b[0] - a[0]) * sc, (b[1] - a[1]) * sc, (b[2] - a[2]) * sc};
    double v[3] = {(e[0] - a[0]) * sc, (e[1] - a[1]) * sc, (e[2] - a[2]) * sc};
    double q[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    double D = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]) / 3.0;
    if (!(T > 0) || !isfinite(T) || !isfinite(D) || !(D > 1e-6 * T * T)) return 0;
    double l = sqrt(3.0 * D);
    x[0] = q[0] / l, x[1] = q[1] / l, x[2] = q[2] / l;
    return 1;
}

/* The general path: the smallest eigenvector of the covariance of region
 * r's points about their centroid c, into nr (not yet oriented); mn is the
 * region's mean normal, for the undetermined cases. */
static void covariance_normal(const fct_polygonization *p, uint32_t r, const double c[3],
                              const double mn[3], double nr[3])
{
    double C[9] = {0};
    uint32_t n = 0;
    region_points(p, r, c, C, &n);
    double w[3], V[9];
    if (fast_normal(C, mn, nr, w) && w[1] - w[0] > 1e-9 * w[2]) {
        V[0] = nr[0], V[3] = nr[1], V[6] = nr[2]; /* only column 0 is used below */
    } else {
        sym3_eigen(C, w, V);
        nr[0] = V[0], nr[1] = V[3], nr[2] = V[6];
    }
    double scale = fabs(w[2]);
    if (!(scale > 0)) {
        /* All points equal: only the triangles' direction is known. */
        if (mn[0] != 0 || mn[1] != 0 || mn[2] != 0) nr[0] = mn[0], nr[1] = mn[1], nr[2] = mn[2];
    } else if (w[1] - w[0] <= 1e-9 * scale) {
        /* Smallest eigenvector undetermined: mean normal within span(V0, V1). */
        double e0[3] = {V[0], V[3], V[6]}, e1[3] = {V[1], V[4], V[7]};
        double a0 = mn[0] * e0[0] + mn[1] * e0[1] + mn[2] * e0[2];
        double a1 = mn[0] * e1[0] + mn[1] * e1[1] + mn[2] * e1[2];
        double q[3] = {a0 * e0[0] + a1 * e1[0], a0 * e0[1] + a1 * e1[1], a0 * e0[2] + a1 * e1[2]};
        double l = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
        if (l > 1e-12) nr[0] = q[0] / l, nr[1] = q[1] / l, nr[2] = q[2] / l;
    }
}

static void fit_one(fct_polygonization *p, uint32_t r)
{
    const double *mn = p->normal + 3 * (size_t)r;
    double c[3], nr[3];
    uint32_t l0 = p->region_loops[r], a0 = p->loop_offsets[l0];
    if (p->region_loops[r + 1] == l0 + 1 && p->loop_offsets[l0 + 1] - a0 == 3) {
        /* One loop of three corners (a one-triangle region, most regions on
         * finely curved meshes): its points are loaded once, for the
         * centroid and the plane, instead of by region_points' general
         * loop.  Same sums in the same order (from 0, as there). */
        const double *pos = p->mesh->positions;
        const uint32_t *ids = p->loop_verts + a0;
        const double *a = pos + 3 * (size_t)ids[0], *b = pos + 3 * (size_t)ids[1],
                     *e = pos + 3 * (size_t)ids[2];
        for (int k = 0; k < 3; k++) {
            double s = 0.0;
            s += a[k], s += b[k], s += e[k];
            c[k] = s / 3u;
        }
        if (!three_point_normal(a, b, e, c, nr)) covariance_normal(p, r, c, mn, nr);
    } else {
        double s[3] = {0, 0, 0};
        uint32_t n = 0;
        region_points(p, r, NULL, s, &n);
        c[0] = s[0] / n, c[1] = s[1] / n, c[2] = s[2] / n;
        covariance_normal(p, r, c, mn, nr);
    }
    if (nr[0] * mn[0] + nr[1] * mn[1] + nr[2] * mn[2] < 0)
        nr[0] = -nr[0], nr[1] = -nr[1], nr[2] = -nr[2];
    double *pl = p->plane + 4 * (size_t)r;
    pl[0] = nr[0], pl[1] = nr[1], pl[2] = nr[2];
    pl[3] = -(nr[0] * c[0] + nr[1] * c[1] + nr[2] * c[2]);
}

/* Move region r's outer loop (largest |projected area|) to the front. */
static void outer_first(fct_polygonization *p, uint32_t r, uint32_t *scratch)
{
    uint32_t l0 = p->region_loops[r], l1 = p->region_loops[r + 1];
    if (l1 - l0 < 2) return;
    const double *n = p->plane + 4 * (size_t)r;
    const double *o = p->centroid + 3 * (size_t)r;
    uint32_t best = l0;
    double best_a = -1.0;
    for (uint32_t l = l0; l < l1; l++) {
        double va[3];
        uint32_t a = p->loop_offsets[l], b = p->loop_offsets[l + 1];
        fcti_loop_vector_area(va, NULL, p->mesh->positions, p->loop_verts + a, b - a, o);
        double s = fabs(va[0] * n[0] + va[1] * n[1] + va[2] * n[2]);
        if (s > best_a) best_a = s, best = l;
    }
    if (best == l0) return;
    /* Rebuild the region's block: best loop, then the others in order. */
    uint32_t base = p->loop_offsets[l0], k;
    uint32_t len_best = p->loop_offsets[best + 1] - p->loop_offsets[best];
    memcpy(scratch, p->loop_verts + p->loop_offsets[best], len_best * sizeof(uint32_t));
    k = len_best;
    for (uint32_t l = l0; l < l1; l++) {
        if (l == best) continue;
        uint32_t a = p->loop_offsets[l], b = p->loop_offsets[l + 1];
        memcpy(scratch + k, p->loop_verts + a, (b - a) * sizeof(uint32_t));
        k += b - a;
    }
    memcpy(p->loop_verts + base, scratch, k * sizeof(uint32_t));
    /* Offsets: loops l0 .. best-1 shift right by len_best; best becomes l0. */
    for (uint32_t l = best; l > l0; l--) p->loop_offsets[l] = p->loop_offsets[l - 1] + len_best;
    p->loop_offsets[l0] = base;
}

int fcti_fit_planes(fct_polygonization *p)
{
    p->plane = fct_malloc_array((size_t)p->n_regions, 4 * sizeof(double));
    if (!p->plane) return FCT_ERR_NOMEM;
    uint32_t max_len = 0;
    for (uint32_t r = 0; r < p->n_regions; r++) {
        fit_one(p, r);
        uint32_t l0 = p->region_loops[r], l1 = p->region_loops[r + 1];
        if (l1 - l0 >= 2) {
            uint32_t len = p->loop_offsets[l1] - p->loop_offsets[l0];
            if (len > max_len) max_len = len;
        }
    }
    if (max_len == 0) return FCT_OK;
    uint32_t *scratch = fct_malloc_array(max_len, sizeof(uint32_t));
    if (!scratch) return FCT_ERR_NOMEM;
    for (uint32_t r = 0; r < p->n_regions; r++) outer_first(p, r, scratch);
    free(scratch);
    return FCT_OK;
}
