/* Phase 4 of the polygonization: the output vertices.
 *
 * Output vertices are the input vertices on some loop, numbered in input
 * order (so at eps = 1 on a mesh without coplanar neighbours the output
 * vertices are the input vertices in the same order); interior vertices are
 * dropped.  An "incarnation" of a vertex is its orthogonal projection on the
 * plane of one region it bounds (counted once per region, even where a loop
 * passes the vertex twice).
 *
 * FCT_PLACE_AVERAGE (paper): the mean of the incarnations.
 * FCT_PLACE_LSQ: the x minimising sum_r (n_r.x + d_r)^2 + w |x - a|^2, with a
 * the average and w = opts.lsq_weight: the normal equations
 * (sum n n^T + w I) x = w a - sum d_r n_r are symmetric positive definite for
 * w > 0 and solved by Cholesky.  A vertex on three or more regions moves near
 * the corner where their planes meet, one on two regions near their common
 * line, so polygons stay flat where planes meet.
 *
 * The average is summed region by region straight into the output vertices
 * (each region adds its projections), in O(P_s) time with no list.  The
 * least-squares placement needs each vertex's planes together, so its
 * incarnations are gathered in a vertex -> regions list (counting pass,
 * offsets, fill pass): O(P_s) time and memory, no per-vertex allocation. */
#include "poly_internal.h"

#include <math.h>
#include <string.h>

/* Solve the SPD system M x = b (M row-major, upper triangle read).  Returns 0
 * when M was not positive definite (x untouched). */
static int solve_spd3(const double M[9], const double b[3], double x[3])
{
    double l00 = M[0];
    if (!(l00 > 0)) return 0;
    l00 = sqrt(l00);
    double l10 = M[1] / l00, l20 = M[2] / l00;
    double d11 = M[4] - l10 * l10;
    if (!(d11 > 0)) return 0;
    double l11 = sqrt(d11);
    double l21 = (M[5] - l20 * l10) / l11;
    double d22 = M[8] - l20 * l20 - l21 * l21;
    if (!(d22 > 0)) return 0;
    double l22 = sqrt(d22);
    double y0 = b[0] / l00, y1 = (b[1] - l10 * y0) / l11, y2 = (b[2] - l20 * y0 - l21 * y1) / l22;
    x[2] = y2 / l22;
    x[1] = (y1 - l21 * x[2]) / l11;
    x[0] = (y0 - l10 * x[1] - l20 * x[2]) / l00;
    return 1;
}

/* Vector area (outer plus holes, which run the other way), |area| and loop
 * vertex mean of every output polygon, from the final positions. */
static int poly_areas(fct_polygonization *p)
{
    p->poly_vecarea = fct_malloc_array(p->n_regions, 3 * sizeof(double));
    p->poly_area = fct_malloc_array(p->n_regions, sizeof(double));
    p->poly_center = fct_malloc_array(p->n_regions, 3 * sizeof(double));
    if (!p->poly_vecarea || !p->poly_area || !p->poly_center) return FCT_ERR_NOMEM;
    for (uint32_t r = 0; r < p->n_regions; r++) {
        double *va = p->poly_vecarea + 3 * (size_t)r, *c = p->poly_center + 3 * (size_t)r;
        const double *o = p->centroid + 3 * (size_t)r;
        va[0] = va[1] = va[2] = c[0] = c[1] = c[2] = 0.0;
        uint32_t l0 = p->region_loops[r], l1 = p->region_loops[r + 1];
        uint32_t a = p->loop_offsets[l0], b = p->loop_offsets[l1];
        /* The loop vertices are summed in the same pass as the vector area
         * (in loop order, which is their order in loop_verts): one read. */
        for (uint32_t l = l0; l < l1; l++) {
            double lv[3];
            uint32_t la = p->loop_offsets[l], lb = p->loop_offsets[l + 1];
            fcti_loop_vector_area(lv, c, p->vertices, p->loop_verts + la, lb - la, o);
            va[0] += lv[0], va[1] += lv[1], va[2] += lv[2];
        }
        for (int k = 0; k < 3; k++) c[k] = b > a ? c[k] / (b - a) : o[k];
        p->poly_area[r] = fcti_norm3(va);
    }
    return FCT_OK;
}

/* For every region r and every distinct vertex v on r's loops: count
 * (inc == NULL: inc_off[v + 1]++) or append r to v's list (inc_off[v] is the
 * fill cursor, and ends at the start of v + 1). */
static void gather(const fct_polygonization *p, uint32_t *last, uint32_t *inc_off, uint32_t *inc)
{
    for (uint32_t v = 0; v < p->n_vout; v++) last[v] = FCT_NONE;
    for (uint32_t r = 0; r < p->n_regions; r++) {
        uint32_t a = p->loop_offsets[p->region_loops[r]];
        uint32_t b = p->loop_offsets[p->region_loops[r + 1]];
        for (uint32_t i = a; i < b; i++) {
            uint32_t v = p->loop_verts[i];
            if (last[v] == r) continue;
            last[v] = r;
            if (inc) inc[inc_off[v]++] = r;
            else inc_off[v + 1]++;
        }
    }
}

/* FCT_PLACE_AVERAGE: every output vertex becomes the mean of its
 * projections on the planes of the distinct regions it bounds.  cnt has
 * n_vout zeroed entries, last n_vout (any contents). */
static void average_scatter(fct_polygonization *p, uint32_t *last, uint32_t *cnt)
{
    const double *pos = p->mesh->positions;
    double *acc = p->vertices;
    const uint32_t nv = p->n_vout;
    for (uint32_t v = 0; v < nv; v++) last[v] = FCT_NONE;
    memset(acc, 0, 3 * (size_t)nv * sizeof *acc);
    for (uint32_t r = 0; r < p->n_regions; r++) {
        uint32_t a = p->loop_offsets[p->region_loops[r]];
        uint32_t b = p->loop_offsets[p->region_loops[r + 1]];
        const double *pl = p->plane + 4 * (size_t)r;
        for (uint32_t i = a; i < b; i++) {
            uint32_t v = p->loop_verts[i];
            if (last[v] == r) continue;
            last[v] = r;
            const double *x = pos + 3 * (size_t)p->vertex_source[v];
            double s = pl[0] * x[0] + pl[1] * x[1] + pl[2] * x[2] + pl[3];
            double *o = acc + 3 * (size_t)v;
            for (int k = 0; k < 3; k++) o[k] += x[k] - s * pl[k];
            cnt[v]++;
        }
    }
    for (uint32_t v = 0; v < nv; v++) {
        double *o = acc + 3 * (size_t)v;
        for (int k = 0; k < 3; k++) o[k] /= cnt[v];
    }
}

/* FCT_PLACE_LSQ: every output vertex gets the least-squares point of the
 * planes of the distinct regions it bounds, pulled toward their average.
 * The planes of a vertex are needed together, so they are gathered first
 * into a vertex -> regions list.  inc_off has n_vout + 1 zeroed entries,
 * last n_vout (any contents). */
static int place_lsq(fct_polygonization *p, uint32_t *last, uint32_t *inc_off)
{
    const double *pos = p->mesh->positions;
    const uint32_t nv = p->n_vout;
    const double w = p->opts.lsq_weight;
    /* Count incarnations (distinct regions per vertex), then fill. */
    gather(p, last, inc_off, NULL);
    for (uint32_t v = 0; v < nv; v++) inc_off[v + 1] += inc_off[v];
    uint32_t *inc = fct_malloc_array(inc_off[nv], sizeof(uint32_t));
    if (!inc) return FCT_ERR_NOMEM;
    gather(p, last, inc_off, inc);
    /* inc_off[v] now holds the end of v's list; its start is inc_off[v-1]. */
    for (uint32_t v = 0; v < nv; v++) {
        uint32_t a = v ? inc_off[v - 1] : 0, b = inc_off[v];
        const double *x = pos + 3 * (size_t)p->vertex_source[v];
        double avg[3] = {0, 0, 0};
        double M[9] = {0}, rhs[3] = {0, 0, 0};
        for (uint32_t i = a; i < b; i++) {
            const double *pl = p->plane + 4 * (size_t)inc[i];
            double s = pl[0] * x[0] + pl[1] * x[1] + pl[2] * x[2] + pl[3];
            for (int k = 0; k < 3; k++) avg[k] += x[k] - s * pl[k];
            M[0] += pl[0] * pl[0], M[1] += pl[0] * pl[1], M[2] += pl[0] * pl[2];
            M[4] += pl[1] * pl[1], M[5] += pl[1] * pl[2], M[8] += pl[2] * pl[2];
            for (int k = 0; k < 3; k++) rhs[k] -= pl[3] * pl[k];
        }
        double *o = p->vertices + 3 * (size_t)v;
        uint32_t cnt = b - a;
        for (int k = 0; k < 3; k++) o[k] = cnt ? avg[k] / cnt : x[k];
        if (cnt > 1) {
            /* Solve for the offset from the average: better conditioned
             * when the model sits far from the origin. */
            double y[3];
            double Ms[9] = {M[0] + w, M[1], M[2], M[1], M[4] + w, M[5], M[2], M[5], M[8] + w};
            double r2[3]; /* rhs - N a, N = sum n n^T */
            for (int k = 0; k < 3; k++)
                r2[k] = rhs[k] - (Ms[3 * k] * o[0] + Ms[3 * k + 1] * o[1] + Ms[3 * k + 2] * o[2]) +
                        w * o[k];
            if (solve_spd3(Ms, r2, y))
                for (int k = 0; k < 3; k++) o[k] += y[k];
        }
    }
    free(inc);
    return FCT_OK;
}

int fcti_place_vertices(fct_polygonization *p)
{
    const fct_mesh *m = p->mesh;
    int rc = FCT_OK;
    uint32_t *vmap = NULL, *last = NULL, *inc_off = NULL;
    const size_t ps = p->polygon_space;

    /* Loop vertices are marked in a bitset (an eighth of a word per input
     * vertex, so it stays in cache while the loops scatter into it); only
     * marked vertices get a vmap entry, written in the numbering pass. */
    const uint32_t n_in = m->n_vertices;
    uint64_t *on_loop = fct_calloc_array(((size_t)n_in + 63) / 64, sizeof(uint64_t));
    vmap = fct_malloc_array(n_in, sizeof(uint32_t));
    if (!on_loop || !vmap) {
        free(on_loop);
        rc = FCT_ERR_NOMEM;
        goto done;
    }
    for (size_t i = 0; i < ps; i++) {
        uint32_t v = p->loop_verts[i];
        on_loop[v >> 6] |= (uint64_t)1 << (v & 63);
    }
    uint32_t nv = 0;
    const size_t n_words = ((size_t)n_in + 63) / 64;
    for (size_t wd = 0; wd < n_words; wd++) nv += (uint32_t)__builtin_popcountll(on_loop[wd]);
    p->n_vout = nv;
    p->vertices = fct_malloc_array(nv, 3 * sizeof(double));
    p->vertex_source = fct_malloc_array(nv, sizeof(uint32_t));
    last = fct_malloc_array(nv, sizeof(uint32_t));
    inc_off = fct_calloc_array((size_t)nv + 1, sizeof(uint32_t));
    if (!p->vertices || !p->vertex_source || !last || !inc_off) {
        free(on_loop);
        rc = FCT_ERR_NOMEM;
        goto done;
    }
    uint32_t k = 0;
    for (size_t wd = 0; wd < n_words; wd++)
        for (uint64_t bits = on_loop[wd]; bits; bits &= bits - 1) {
            uint32_t v = (uint32_t)(64 * wd) + (uint32_t)__builtin_ctzll(bits);
            vmap[v] = k;
            p->vertex_source[k++] = v;
        }
    free(on_loop);
    for (size_t i = 0; i < ps; i++) p->loop_verts[i] = vmap[p->loop_verts[i]];

    if (p->opts.place == FCT_PLACE_LSQ) {
        rc = place_lsq(p, last, inc_off);
    } else {
        /* The average needs no vertex -> regions lists: each region adds
         * its incarnations into its vertices' sums, in region order, which
         * is the order the lists would have held (same bits). */
        average_scatter(p, last, inc_off);
    }
    if (!rc) rc = poly_areas(p);
done:
    free(vmap);
    free(last);
    free(inc_off);
    return rc;
}
