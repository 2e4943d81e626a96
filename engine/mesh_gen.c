/* Parametric meshes for tests, the sample collection and benchmarks. */
#include "engine_internal.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

/* A growable triangle list: generators know their sizes, so this is sized
 * once and only checked. */
typedef struct tri_builder {
    double *pos;
    uint32_t *idx;
    uint32_t nv, nt, cap_v, cap_t;
} tri_builder;

static int tb_init(tri_builder *b, size_t nv, size_t nt)
{
    memset(b, 0, sizeof *b);
    if (nv > UINT32_MAX || nt > UINT32_MAX / 3)
        return fct_error_set(FCT_ERR_LIMIT, "generated mesh too large");
    b->pos = fct_malloc_array(nv, 3 * sizeof(double));
    b->idx = fct_malloc_array(nt, 3 * sizeof(uint32_t));
    b->cap_v = (uint32_t)nv;
    b->cap_t = (uint32_t)nt;
    if (!b->pos || !b->idx) {
        free(b->pos);
        free(b->idx);
        return FCT_ERR_NOMEM;
    }
    return FCT_OK;
}

static uint32_t tb_vert(tri_builder *b, double x, double y, double z)
{
    double *p = b->pos + 3 * (size_t)b->nv;
    p[0] = x;
    p[1] = y;
    p[2] = z;
    return b->nv++;
}

static void tb_tri(tri_builder *b, uint32_t a, uint32_t c, uint32_t d)
{
    uint32_t *t = b->idx + 3 * (size_t)b->nt++;
    t[0] = a;
    t[1] = c;
    t[2] = d;
}

/* Quad a-b-c-d counter-clockwise seen from outside: two triangles. */
static void tb_quad(tri_builder *b, uint32_t a, uint32_t c, uint32_t d, uint32_t e)
{
    tb_tri(b, a, c, d);
    tb_tri(b, a, d, e);
}

static int tb_finish(tri_builder *b, fct_mesh **out)
{
    int rc = fct_mesh_new_copy(out, b->nv, b->pos, b->nt, NULL, b->idx, NULL);
    free(b->pos);
    free(b->idx);
    return rc;
}

int fct_gen_box(fct_mesh **out, double sx, double sy, double sz, uint32_t n)
{
    *out = NULL;
    if (n < 1 || n > 4096)
        return fct_error_set(FCT_ERR_INVALID, "box: subdivision %u out of range", n);
    size_t L = (size_t)n + 1;
    /* Vertex index of each lattice point on the surface, so sides share
     * their border vertices and the box is closed. */
    uint32_t *lat = fct_malloc_array(L * L * L, sizeof(uint32_t));
    if (!lat) return FCT_ERR_NOMEM;
    for (size_t i = 0; i < L * L * L; i++) lat[i] = FCT_NONE;
    tri_builder b;
    int rc = tb_init(&b, 6 * L * L, 12 * (size_t)n * n);
    if (rc) {
        free(lat);
        return rc;
    }
    const double size[3] = {sx, sy, sz};
    for (int a = 0; a < 3; a++)
        for (int sgn = 0; sgn < 2; sgn++) {
            int u = (a + 1) % 3, v = (a + 2) % 3;
            if (!sgn) { /* -a side: swap so u x v points outward */
                int t = u;
                u = v;
                v = t;
            }
            uint32_t q[4];
            for (uint32_t s = 0; s < n; s++)
                for (uint32_t t = 0; t < n; t++) {
                    static const int ds[4] = {0, 1, 1, 0}, dt[4] = {0, 0, 1, 1};
                    for (int c = 0; c < 4; c++) {
                        uint32_t g[3];
                        g[a] = sgn ? n : 0;
                        g[u] = s + (uint32_t)ds[c];
                        g[v] = t + (uint32_t)dt[c];
                        size_t key = ((size_t)g[0] * L + g[1]) * L + g[2];
                        if (lat[key] == FCT_NONE) {
                            double p[3];
                            for (int k = 0; k < 3; k++)
                                p[k] = size[k] * ((double)g[k] / (double)n - 0.5);
                            lat[key] = tb_vert(&b, p[0], p[1], p[2]);
                        }
                        q[c] = lat[key];
                    }
                    tb_quad(&b, q[0], q[1], q[2], q[3]);
                }
        }
    free(lat);
    return tb_finish(&b, out);
}

int fct_gen_sphere(fct_mesh **out, double r, uint32_t stacks, uint32_t slices)
{
    *out = NULL;
    if (stacks < 2 || slices < 3 || stacks > 65536 || slices > 65536)
        return fct_error_set(FCT_ERR_INVALID, "sphere: %u stacks, %u slices out of range", stacks,
                             slices);
    tri_builder b;
    int rc = tb_init(&b, (size_t)(stacks - 1) * slices + 2, 2 * (size_t)slices * (stacks - 1));
    if (rc) return rc;
    uint32_t north = tb_vert(&b, 0, 0, r);
    for (uint32_t i = 1; i < stacks; i++) {
        double th = PI * i / stacks;
        for (uint32_t j = 0; j < slices; j++) {
            double ph = 2 * PI * j / slices;
            tb_vert(&b, r * sin(th) * cos(ph), r * sin(th) * sin(ph), r * cos(th));
        }
    }
    uint32_t south = tb_vert(&b, 0, 0, -r);
#define RING(i, j) (1u + ((i)-1u) * slices + ((j) % slices))
    for (uint32_t j = 0; j < slices; j++) tb_tri(&b, north, RING(1, j), RING(1, j + 1));
    for (uint32_t i = 1; i + 1 < stacks; i++)
        for (uint32_t j = 0; j < slices; j++)
            tb_quad(&b, RING(i, j), RING(i + 1, j), RING(i + 1, j + 1), RING(i, j + 1));
    for (uint32_t j = 0; j < slices; j++)
        tb_tri(&b, RING(stacks - 1, j), south, RING(stacks - 1, j + 1));
#undef RING
    return tb_finish(&b, out);
}

/* Cylinder (apex = 0) or cone (apex = 1) along z. */
static int gen_round(fct_mesh **out, double r, double h, uint32_t slices, uint32_t stacks, int apex)
{
    *out = NULL;
    if (slices < 3 || stacks < 1 || slices > 1000000 || stacks > 1000000)
        return fct_error_set(FCT_ERR_INVALID, "%s: %u slices, %u stacks out of range",
                             apex ? "cone" : "cylinder", slices, stacks);
    uint32_t rings = apex ? stacks : stacks + 1;
    tri_builder b;
    int rc = tb_init(&b, (size_t)rings * slices + 3, 2 * (size_t)slices * (stacks + 1));
    if (rc) return rc;
    for (uint32_t k = 0; k < rings; k++) {
        double z = -h / 2 + h * k / stacks;
        double rr = apex ? r * (1.0 - (double)k / stacks) : r;
        for (uint32_t j = 0; j < slices; j++) {
            double ph = 2 * PI * j / slices;
            tb_vert(&b, rr * cos(ph), rr * sin(ph), z);
        }
    }
#define RV(k, j) ((k)*slices + ((j) % slices))
    for (uint32_t k = 0; k + 1 < rings; k++)
        for (uint32_t j = 0; j < slices; j++)
            tb_quad(&b, RV(k, j), RV(k, j + 1), RV(k + 1, j + 1), RV(k + 1, j));
    uint32_t bottom = tb_vert(&b, 0, 0, -h / 2);
    for (uint32_t j = 0; j < slices; j++) tb_tri(&b, bottom, RV(0, j + 1), RV(0, j));
    uint32_t top = tb_vert(&b, 0, 0, h / 2);
    uint32_t k = rings - 1;
    for (uint32_t j = 0; j < slices; j++) {
        if (apex) tb_tri(&b, RV(k, j), RV(k, j + 1), top);
        else tb_tri(&b, top, RV(k, j), RV(k, j + 1));
    }
#undef RV
    return tb_finish(&b, out);
}

int fct_gen_cylinder(fct_mesh **out, double r, double h, uint32_t slices, uint32_t stacks)
{
    return gen_round(out, r, h, slices, stacks, 0);
}

int fct_gen_cone(fct_mesh **out, double r, double h, uint32_t slices, uint32_t stacks)
{
    return gen_round(out, r, h, slices, stacks, 1);
}

int fct_gen_torus(fct_mesh **out, double R, double r, uint32_t nu, uint32_t nv)
{
    *out = NULL;
    if (nu < 3 || nv < 3 || nu > 65536 || nv > 65536)
        return fct_error_set(FCT_ERR_INVALID, "torus: %u x %u out of range", nu, nv);
    tri_builder b;
    int rc = tb_init(&b, (size_t)nu * nv, 2 * (size_t)nu * nv);
    if (rc) return rc;
    for (uint32_t i = 0; i < nu; i++)
        for (uint32_t j = 0; j < nv; j++) {
            double u = 2 * PI * i / nu, v = 2 * PI * j / nv;
            tb_vert(&b, (R + r * cos(v)) * cos(u), (R + r * cos(v)) * sin(u), r * sin(v));
        }
#define TV(i, j) (((i) % nu) * nv + ((j) % nv))
    for (uint32_t i = 0; i < nu; i++)
        for (uint32_t j = 0; j < nv; j++)
            tb_quad(&b, TV(i, j), TV(i + 1, j), TV(i + 1, j + 1), TV(i, j + 1));
#undef TV
    return tb_finish(&b, out);
}

/* Grid plate over [-1,1]^2; cells inside [-h,h]^2 are removed (hole) or
 * raised (bump).  Unused vertices are compacted away. */
static int gen_plate(fct_mesh **out, uint32_t n, double h, int bump, double height)
{
    *out = NULL;
    if (n < 1 || n > 8192) return fct_error_set(FCT_ERR_INVALID, "plate: %u cells out of range", n);
    size_t L = (size_t)n + 1;
    uint32_t *map = fct_malloc_array(L * L, sizeof(uint32_t));
    if (!map) return FCT_ERR_NOMEM;
    for (size_t i = 0; i < L * L; i++) map[i] = FCT_NONE;
    tri_builder b;
    int rc = tb_init(&b, L * L, 2 * (size_t)n * n);
    if (rc) {
        free(map);
        return rc;
    }
    for (uint32_t i = 0; i < n; i++)
        for (uint32_t j = 0; j < n; j++) {
            double cx = -1 + 2 * (i + 0.5) / n, cy = -1 + 2 * (j + 0.5) / n;
            int inside = h > 0 && fabs(cx) < h && fabs(cy) < h;
            if (inside && !bump) continue;
            uint32_t q[4];
            static const uint32_t di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
            for (int c = 0; c < 4; c++) {
                size_t gi = i + di[c], gj = j + dj[c];
                size_t key = gi * L + gj;
                if (map[key] == FCT_NONE) {
                    double x = -1 + 2.0 * (double)gi / n, y = -1 + 2.0 * (double)gj / n, z = 0;
                    if (bump && h > 0 && fabs(x) < h && fabs(y) < h) {
                        double s = cos(PI / 2 * x / h) * cos(PI / 2 * y / h);
                        z = height * s * s;
                    }
                    map[key] = tb_vert(&b, x, y, z);
                }
                q[c] = map[key];
            }
            tb_quad(&b, q[0], q[1], q[2], q[3]);
        }
    free(map);
    return tb_finish(&b, out);
}

int fct_gen_plate_hole(fct_mesh **out, uint32_t n, double h) { return gen_plate(out, n, h, 0, 0); }

int fct_gen_plate_bump(fct_mesh **out, uint32_t n, double h, double height)
{
    return gen_plate(out, n, h, 1, height);
}

int fct_mesh_shuffle(fct_mesh *m, uint64_t seed)
{
    uint64_t st = seed;
    int rc = FCT_OK;
    uint32_t nv = m->n_vertices, nf = m->n_faces;
    uint32_t *perm = fct_malloc_array(nv, sizeof(uint32_t));
    uint32_t *forder = fct_malloc_array(nf, sizeof(uint32_t));
    uint32_t *sizes = fct_malloc_array(nf, sizeof(uint32_t));
    size_t n_idx = m->face_offsets ? m->face_offsets[nf] : 3 * (size_t)nf;
    uint32_t *idx = fct_malloc_array(n_idx, sizeof(uint32_t));
    uint8_t *col = m->face_colors ? fct_malloc_array(nf, 4) : NULL;
    double *pos = fct_malloc_array(nv, 3 * sizeof(double));
    fct_mesh tmp;
    memset(&tmp, 0, sizeof tmp);
    if (!perm || !forder || !sizes || !idx || !pos || (m->face_colors && !col)) {
        rc = FCT_ERR_NOMEM;
        goto done;
    }
    /* perm[old] = new */
    for (uint32_t i = 0; i < nv; i++) perm[i] = i;
    for (uint32_t i = nv; i > 1; i--) {
        uint32_t j = (uint32_t)(fct_rand_next(&st) % i);
        uint32_t t = perm[i - 1];
        perm[i - 1] = perm[j];
        perm[j] = t;
    }
    for (uint32_t i = 0; i < nf; i++) forder[i] = i;
    for (uint32_t i = nf; i > 1; i--) {
        uint32_t j = (uint32_t)(fct_rand_next(&st) % i);
        uint32_t t = forder[i - 1];
        forder[i - 1] = forder[j];
        forder[j] = t;
    }
    for (uint32_t v = 0; v < nv; v++)
        memcpy(pos + 3 * (size_t)perm[v], m->positions + 3 * (size_t)v, 3 * sizeof(double));
    size_t o = 0;
    for (uint32_t i = 0; i < nf; i++) {
        uint32_t f = forder[i];
        uint32_t s = fct_mesh_face_size(m, f);
        const uint32_t *fv = fct_mesh_face_verts(m, f);
        uint32_t rot = s ? (uint32_t)(fct_rand_next(&st) % s) : 0;
        sizes[i] = s;
        for (uint32_t k = 0; k < s; k++) idx[o + k] = perm[fv[(k + rot) % s]];
        o += s;
        if (col) memcpy(col + 4 * (size_t)i, m->face_colors + 4 * (size_t)f, 4);
    }
    tmp.n_vertices = nv;
    tmp.positions = pos;
    pos = NULL;
    rc = fcti_mesh_set_faces(&tmp, nf, m->face_offsets ? sizes : NULL, idx, col, NULL);
    if (rc) goto done;
    /* Swap the new arrays into m; tmp takes the old ones to free. */
    {
        fct_mesh old = *m;
        *m = tmp;
        tmp = old;
    }
done:
    free(tmp.positions);
    free(tmp.triangles);
    free(tmp.tri_face);
    free(tmp.face_offsets);
    free(tmp.face_indices);
    free(tmp.face_colors);
    free(pos);
    free(perm);
    free(forder);
    free(sizes);
    free(idx);
    free(col);
    return rc;
}
