/* The "poly" descriptor: blocks built from a model's polygons sorted by area,
 * per polygonization (docs/descriptor.md describes every block). */
#include "desc_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Blocks per eps, in this order. */
enum {
    B_CUM,  /* cumulative area share of the k largest polygons */
    B_LOGA, /* area-weighted histogram of log(area share) */
    B_ANG,  /* normal angles between the largest polygons, weight a_i a_j */
    B_DIST, /* centroid distances between them over the RMS radius */
    B_AXIS, /* area-weighted |n . e_k| against the surface's principal axes */
    B_COMP, /* area-weighted compactness of the polygons */
    B_ELON, /* area-weighted elongation of the polygons */
    N_BLOCKS
};
static const uint32_t block_len[N_BLOCKS] = {14, 16, 12, 12, 24, 8, 8};
/* Block weights, chosen by bench_descriptor --tune on SHREC 2007 (coordinate
 * search on FT + mAP, rounded; docs/descriptor.md). */
static const double block_w[N_BLOCKS] = {3, 0.5, 1, 1.5, 1, 0.7, 0.7};
#define TOP_M 12       /* polygons that enter the pair blocks */
#define TOP_SHAPE 128  /* polygons that enter the shape blocks */
#define TOP_SORTED 128 /* the cumulative grid's last k; no block needs more in order */
#define LOGA_LO (-12.0)
#define DIST_HI 2.5

static const uint32_t cum_k[14] = {1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64, 96, 128};

static uint32_t per_eps(void)
{
    uint32_t n = 0;
    for (int b = 0; b < N_BLOCKS; b++) n += block_len[b];
    return n;
}

uint32_t fcti_poly_blocks(uint32_t *len, const char **name, uint32_t cap)
{
    static const char *const names[N_BLOCKS] = {"cum",  "loga", "ang", "dist",
                                                "axis", "comp", "elon"};
    for (uint32_t b = 0; b < N_BLOCKS && b < cap; b++) {
        len[b] = block_len[b];
        name[b] = names[b];
    }
    return N_BLOCKS;
}

uint32_t fcti_poly_dim(const fct_desc_params *p) { return p->n_eps * per_eps(); }

/* The surface's frame: area-weighted centroid, RMS radius and principal axes
 * (rows of axis, largest spread first). */
typedef struct frame {
    double c[3], rms, axis[9], ev[3];
} frame;

/* Eigen-decomposition of a symmetric 3x3 matrix by Jacobi rotations:
 * eigenvalues in ev (decreasing), eigenvectors as rows of V. */
static void eig3(const double A_in[9], double ev[3], double V[9])
{
    double A[9];
    memcpy(A, A_in, sizeof A);
    double W[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    for (int sweep = 0; sweep < 32; sweep++) {
        double off = A[1] * A[1] + A[2] * A[2] + A[5] * A[5];
        if (off < 1e-30 * (A[0] * A[0] + A[4] * A[4] + A[8] * A[8]) || off == 0) break;
        for (int p = 0; p < 2; p++)
            for (int q = p + 1; q < 3; q++) {
                double apq = A[3 * p + q];
                if (apq == 0) continue;
                double th = (A[3 * q + q] - A[3 * p + p]) / (2 * apq);
                double t = (th >= 0 ? 1 : -1) / (fabs(th) + sqrt(th * th + 1));
                double c = 1 / sqrt(t * t + 1), s = t * c;
                for (int k = 0; k < 3; k++) { /* A = J^T A J */
                    double akp = A[3 * k + p], akq = A[3 * k + q];
                    A[3 * k + p] = c * akp - s * akq;
                    A[3 * k + q] = s * akp + c * akq;
                }
                for (int k = 0; k < 3; k++) {
                    double apk = A[3 * p + k], aqk = A[3 * q + k];
                    A[3 * p + k] = c * apk - s * aqk;
                    A[3 * q + k] = s * apk + c * aqk;
                }
                for (int k = 0; k < 3; k++) {
                    double wkp = W[3 * k + p], wkq = W[3 * k + q];
                    W[3 * k + p] = c * wkp - s * wkq;
                    W[3 * k + q] = s * wkp + c * wkq;
                }
            }
    }
    int idx[3] = {0, 1, 2};
    double d[3] = {A[0], A[4], A[8]};
    for (int i = 0; i < 3; i++)
        for (int j = i + 1; j < 3; j++)
            if (d[idx[j]] > d[idx[i]]) {
                int t = idx[i];
                idx[i] = idx[j];
                idx[j] = t;
            }
    for (int i = 0; i < 3; i++) {
        ev[i] = d[idx[i]];
        for (int k = 0; k < 3; k++) V[3 * i + k] = W[3 * k + idx[i]];
    }
}

static void surface_frame(const fct_mesh *m, frame *f)
{
    /* Second moments are fourth powers of the coordinates: summed in units
     * of the mesh's scale, returned in the mesh's own. */
    const double sc = fcti_mesh_scale(m);
    double A = 0, s[3] = {0, 0, 0}, S[9] = {0};
    for (uint32_t t = 0; t < m->n_triangles; t++) {
        double g[3];
        double ar = fcti_tri_area(g, m, t, sc);
        A += ar;
        for (int k = 0; k < 3; k++) s[k] += ar * g[k];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) S[3 * i + j] += ar * g[i] * g[j];
    }
    memset(f, 0, sizeof *f);
    f->rms = 1;
    f->axis[0] = f->axis[4] = f->axis[8] = 1;
    if (!(A > 0)) return;
    for (int k = 0; k < 3; k++) f->c[k] = s[k] / A;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) S[3 * i + j] = S[3 * i + j] / A - f->c[i] * f->c[j];
    double var = S[0] + S[4] + S[8];
    f->rms = var > 0 ? sqrt(var) / sc : 1;
    eig3(S, f->ev, f->axis);
    for (int k = 0; k < 3; k++) f->c[k] /= sc, f->ev[k] /= sc * sc;
}

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static int poly_blocks(float *out, const fct_polygonization *poly, const frame *f)
{
    fct_poly_view v;
    fct_poly_view_get(&v, poly);
    uint32_t R = v.n_regions;
    if (R == 0) return fct_error_set(FCT_ERR_EMPTY, "poly descriptor: no polygons");
    double total;
    fcti_area_idx *ord = fcti_regions_by_area(&total, &v, TOP_SORTED);
    if (!ord) return FCT_ERR_NOMEM;
    if (!(total > 0)) total = 1;

    double h[64 * N_BLOCKS];
    double *blk[N_BLOCKS];
    uint32_t o = 0;
    for (int b = 0; b < N_BLOCKS; b++) {
        blk[b] = h + o;
        o += block_len[b];
    }
    memset(h, 0, sizeof(double) * o);
    double acc = 0;
    uint32_t ki = 0;
    const uint32_t ncum = block_len[B_CUM];
    for (uint32_t i = 0; i < R; i++) {
        uint32_t r = ord[i].r;
        double share = ord[i].a / total;
        acc += share;
        while (ki < ncum && cum_k[ki] == i + 1) blk[B_CUM][ki++] = acc;
        if (!(share > 0)) continue;
        fcti_hist_add(blk[B_LOGA], block_len[B_LOGA], LOGA_LO, 0, log(share), share);
        const double *n = v.normal + 3 * (size_t)r;
        uint32_t na = block_len[B_AXIS] / 3;
        for (int k = 0; k < 3; k++)
            fcti_hist_add(blk[B_AXIS] + k * na, na, 0, 1, fabs(dot3(n, f->axis + 3 * k)), share);
        if (i < TOP_SHAPE) { /* the rest weigh little and cost a loop walk each */
            fct_sig_polygon s;
            s.area = ord[i].a;
            fcti_region_shape(&s, &v, r);
            fcti_hist_add(blk[B_COMP], block_len[B_COMP], 0, 1, s.compactness, share);
            fcti_hist_add(blk[B_ELON], block_len[B_ELON], 0, 1, s.elongation, share);
        }
    }
    while (ki < ncum) blk[B_CUM][ki++] = acc;
    for (uint32_t i = 0; i < ncum; i++) blk[B_CUM][i] /= ncum;

    uint32_t M = R < TOP_M ? R : TOP_M;
    for (uint32_t i = 0; i < M; i++) {
        uint32_t ri = ord[i].r;
        const double *ni = v.normal + 3 * (size_t)ri, *ci = v.centroid + 3 * (size_t)ri;
        for (uint32_t j = i + 1; j < M; j++) {
            uint32_t rj = ord[j].r;
            const double *nj = v.normal + 3 * (size_t)rj, *cj = v.centroid + 3 * (size_t)rj;
            double w = ord[i].a / total * (ord[j].a / total);
            double d = dot3(ni, nj);
            d = d > 1 ? 1 : d < -1 ? -1 : d;
            fcti_hist_add(blk[B_ANG], block_len[B_ANG], 0, M_PI, acos(d), w);
            double dx = ci[0] - cj[0], dy = ci[1] - cj[1], dz = ci[2] - cj[2];
            fcti_hist_add(blk[B_DIST], block_len[B_DIST], 0, DIST_HI,
                          sqrt(dx * dx + dy * dy + dz * dz) / f->rms, w);
        }
    }
    free(ord);
    for (int b = 0; b < N_BLOCKS; b++) {
        if (b != B_CUM) fcti_normalize(blk[b], block_len[b], 1);
        for (uint32_t i = 0; i < block_len[b]; i++) {
            double x = blk[b][i];
            /* square roots of the histogram bins (Hellinger-style): L1 on them
             * weighs small bins more evenly; / sqrt(len) keeps a flat
             * histogram's sum at 1 */
            if (b != B_CUM) x = sqrt(x) / sqrt((double)block_len[b]);
            *out++ = (float)(x * block_w[b]);
        }
    }
    return FCT_OK;
}

/* Taubin lambda|mu smoothing of the vertex positions (uniform weights over
 * the triangles' edges; each interior edge counted from both sides), `rounds`
 * pairs of steps, into a new mesh with the same triangles. */
static int taubin_copy(fct_mesh **out, const fct_mesh *m, uint32_t rounds)
{
    uint32_t nv = m->n_vertices, nt = m->n_triangles;
    double *pos = malloc(sizeof(double) * 3 * (nv ? nv : 1));
    double *acc = malloc(sizeof(double) * 4 * (nv ? nv : 1));
    int rc = FCT_ERR_NOMEM;
    if (!pos || !acc) goto done;
    memcpy(pos, m->positions, sizeof(double) * 3 * nv);
    for (uint32_t it = 0; it < 2 * rounds; it++) {
        double f = it % 2 ? -0.53 : 0.5;
        memset(acc, 0, sizeof(double) * 4 * nv);
        for (uint32_t t = 0; t < nt; t++) {
            const uint32_t *v = m->triangles + 3 * (size_t)t;
            for (int k = 0; k < 3; k++) {
                uint32_t a = v[k], b = v[(k + 1) % 3];
                for (int d = 0; d < 3; d++) {
                    acc[4 * (size_t)a + d] += pos[3 * (size_t)b + d];
                    acc[4 * (size_t)b + d] += pos[3 * (size_t)a + d];
                }
                acc[4 * (size_t)a + 3] += 1;
                acc[4 * (size_t)b + 3] += 1;
            }
        }
        for (uint32_t a = 0; a < nv; a++) {
            double w = acc[4 * (size_t)a + 3];
            if (!(w > 0)) continue;
            for (int d = 0; d < 3; d++)
                pos[3 * (size_t)a + d] += f * (acc[4 * (size_t)a + d] / w - pos[3 * (size_t)a + d]);
        }
    }
    rc = fct_mesh_new_copy(out, nv, pos, nt, NULL, m->triangles, NULL);
done:
    if (rc == FCT_ERR_NOMEM && !pos) fct_error_set(rc, "descriptor: out of memory");
    free(pos);
    free(acc);
    return rc;
}

/* What the descriptor's own polygonizations are made of: a Taubin-smoothed
 * copy of in->mesh (kept in *own_mesh) when p->taubin > 0, else in->mesh,
 * into *m; half-edges built here (kept in *own_he) when in->he is NULL or
 * the mesh is the copy, into *he. */
static int own_input(const fct_mesh **m, const fct_halfedge **he, fct_mesh **own_mesh,
                     fct_halfedge **own_he, const fct_desc_params *p, const fct_desc_input *in)
{
    int rc = FCT_OK;
    *m = in->mesh;
    *he = in->he;
    if (p->taubin > 0) {
        if ((rc = taubin_copy(own_mesh, *m, p->taubin))) return rc;
        *m = *own_mesh;
        *he = NULL;
    }
    if (!*he) {
        if ((rc = fct_halfedge_new(own_he, *m))) return rc;
        *he = *own_he;
    }
    return rc;
}

int fcti_poly_own(const fct_desc_params *p)
{
    return p->smooth > 0 || p->rule != 0 || p->taubin > 0;
}

int fcti_poly_compute(float *out, const fct_desc_params *p, const fct_desc_input *in)
{
    int own = fcti_poly_own(p);
    if (!own && in->n_poly != p->n_eps)
        return fct_error_set(FCT_ERR_INVALID,
                             "poly descriptor: %u polygonizations given, parameters expect %u",
                             (unsigned)in->n_poly, (unsigned)p->n_eps);
    if (!own && p->n_eps && !in->poly)
        return fct_error_set(FCT_ERR_INVALID,
                             "poly descriptor: %u polygonizations declared but no array given",
                             (unsigned)in->n_poly);
    for (uint32_t e = 0; !own && e < p->n_eps; e++) {
        fct_poly_opts r;
        if (!in->poly[e] || fct_poly_mesh(in->poly[e]) != in->mesh)
            return fct_error_set(FCT_ERR_INVALID, "poly descriptor: polygonization %u is %s",
                                 (unsigned)e, in->poly[e] ? "of another mesh" : "missing");
        fct_poly_opts_get(&r, in->poly[e]);
        if (r.eps != p->eps[e])
            return fct_error_set(FCT_ERR_INVALID,
                                 "poly descriptor: polygonization %u is at eps %g, parameters "
                                 "expect %g",
                                 (unsigned)e, r.eps, p->eps[e]);
    }
    fct_polygonization *mine = NULL;
    fct_mesh *own_mesh = NULL;
    fct_halfedge *own_he = NULL;
    const fct_mesh *om = NULL;
    const fct_halfedge *ohe = NULL;
    int rc = FCT_OK;
    if (own && (rc = own_input(&om, &ohe, &own_mesh, &own_he, p, in))) goto done;
    frame f;
    surface_frame(in->mesh, &f);
    uint32_t pe = per_eps();
    for (uint32_t e = 0; e < p->n_eps; e++) {
        const fct_polygonization *pg = own ? NULL : in->poly[e];
        if (own) {
            /* One eps at a time: each level's blocks need only its own
             * polygonization, so only one is alive at a time. */
            fct_poly_opts o;
            fct_poly_opts_default(&o);
            o.eps = p->eps[e];
            o.smooth_normals = (int)p->smooth;
            o.rule = p->rule ? FCT_GROW_MEAN : FCT_GROW_BASE;
            fct_poly_free(mine);
            mine = NULL;
            if ((rc = fct_poly_new(&mine, om, ohe, &o))) goto done;
            pg = mine;
        }
        if (!pg) {
            rc = fct_error_set(FCT_ERR_INVALID, "poly descriptor: polygonization %u missing",
                               (unsigned)e);
            goto done;
        }
        if ((rc = poly_blocks(out + e * pe, pg, &f))) goto done;
    }
done:
    fct_poly_free(mine);
    fct_halfedge_free(own_he);
    fct_mesh_free(own_mesh);
    return rc;
}
