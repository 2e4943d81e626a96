/* The paper's measures (Table I, eq. 2) and ours for a polygonization.
 *
 * Output area: the sum over polygons of |vector area|, where a polygon's
 * vector area is the sum of its loops' (holes run the other way, so they
 * subtract), from the final vertex positions.  For a planar polygon this is
 * its area; for a non-planar one it is the area of its projection on the
 * plane that maximises it.
 * Output volume: divergence theorem over the polygons, each fanned from the
 * mean c of its loop vertices: sum over polygons of c . vector_area / 3.
 * That is exactly the volume enclosed by the fan triangles, so it does not
 * depend on where the origin is when the output is closed.  NAN when the
 * input is not closed (has a border or a cut edge), as for the input volume.
 * Polygons: regions with at least one loop (a closed piece gives none). */
#include "poly_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Lower median and extremes of the region sizes by a counting pass: sizes
 * are at most n_triangles, and sum to it, so the histogram is O(n). */
static int region_stats(const fct_polygonization *p, fct_poly_report *rep)
{
    uint32_t nr = p->n_regions, mx = 0, mn = UINT32_MAX;
    for (uint32_t r = 0; r < nr; r++) {
        uint32_t s = p->region_size[r];
        if (s > mx) mx = s;
        if (s < mn) mn = s;
    }
    rep->region_min = nr ? mn : 0;
    rep->region_max = mx;
    rep->region_mean = nr ? (double)p->n_triangles / nr : 0.0;
    uint32_t *hist = fct_calloc_array((size_t)mx + 1, sizeof(uint32_t));
    if (!hist) return FCT_ERR_NOMEM;
    for (uint32_t r = 0; r < nr; r++) hist[p->region_size[r]]++;
    uint32_t want = nr ? (nr - 1) / 2 : 0, acc = 0;
    rep->region_median = 0;
    for (uint32_t s = 0; s <= mx; s++) {
        acc += hist[s];
        if (acc > want) {
            rep->region_median = s;
            break;
        }
    }
    free(hist);
    return FCT_OK;
}

/* Input vertices used by a triangle (eq. 2's v_i) into rep->v_in. */
static int used_vertices(fct_poly_report *rep, const fct_mesh *m)
{
    uint8_t *used = fct_calloc_array(m->n_vertices, 1);
    if (!used) return FCT_ERR_NOMEM;
    for (size_t h = 0; h < 3 * (size_t)m->n_triangles; h++) used[m->triangles[h]] = 1;
    uint32_t vi = 0;
    for (uint32_t v = 0; v < m->n_vertices; v++) vi += used[v];
    free(used);
    rep->v_in = vi;
    return FCT_OK;
}

/* Area and volume in and out and their changes (see the top of the file),
 * and compression (eq. 2) with the options' byte sizes. */
static void measures(fct_poly_report *rep, const fct_polygonization *p)
{
    const fct_poly_opts *o = &p->opts;
    double ain = p->area_in, vin = p->volume_in;
    double aout = 0.0, vout = 0.0;
    for (uint32_t r = 0; r < p->n_regions; r++) {
        const double *va = p->poly_vecarea + 3 * (size_t)r, *c = p->poly_center + 3 * (size_t)r;
        aout += p->poly_area[r];
        vout += (va[0] * c[0] + va[1] * c[1] + va[2] * c[2]) / 3.0;
    }
    rep->area_in = ain;
    rep->area_out = aout;
    rep->dA_pct = ain != 0 ? 100.0 * (aout - ain) / ain : NAN;
    if (p->input_closed) {
        rep->volume_in = vin;
        rep->volume_out = vout;
        rep->dV_pct = vin != 0 ? 100.0 * (vout - vin) / vin : NAN;
    } else {
        rep->volume_in = rep->volume_out = rep->dV_pct = NAN;
    }
    double fb = o->float_bytes, ib = o->int_bytes;
    double den = (double)rep->v_in * 3 * fb + (double)p->n_triangles * 3 * ib;
    rep->compression =
        den > 0 ? ((double)p->n_vout * 3 * fb + (double)p->polygon_space * ib) / den : NAN;
}

/* Largest and mean distance of the loop vertices from their region's plane. */
static void plane_distances(fct_poly_report *rep, const fct_polygonization *p)
{
    double dmax = 0.0, dsum = 0.0;
    for (uint32_t r = 0; r < p->n_regions; r++) {
        const double *pl = p->plane + 4 * (size_t)r;
        uint32_t a = p->loop_offsets[p->region_loops[r]];
        uint32_t b = p->loop_offsets[p->region_loops[r + 1]];
        for (uint32_t i = a; i < b; i++) {
            const double *x = p->vertices + 3 * (size_t)p->loop_verts[i];
            double d = fabs(pl[0] * x[0] + pl[1] * x[1] + pl[2] * x[2] + pl[3]);
            if (d > dmax) dmax = d;
            dsum += d;
        }
    }
    rep->plane_dist_max = dmax;
    rep->plane_dist_mean = p->polygon_space ? dsum / p->polygon_space : 0.0;
}

/* P_s and #v counting each polygon's outer loop only, as the paper walks
 * one loop per polygon from its anchor edge. */
static int outer_loops(fct_poly_report *rep, const fct_polygonization *p)
{
    uint8_t *on = fct_calloc_array(p->n_vout, 1);
    if (!on) return FCT_ERR_NOMEM;
    uint32_t ps = 0, nv = 0;
    for (uint32_t r = 0; r < p->n_regions; r++) {
        uint32_t l0 = p->region_loops[r];
        if (p->region_loops[r + 1] == l0) continue;
        for (uint32_t i = p->loop_offsets[l0]; i < p->loop_offsets[l0 + 1]; i++) {
            uint32_t v = p->loop_verts[i];
            nv += !on[v];
            on[v] = 1;
            ps++;
        }
    }
    free(on);
    rep->polygon_space_outer = ps;
    rep->v_out_outer = nv;
    return FCT_OK;
}

int fct_poly_report_get(fct_poly_report *rep, const fct_polygonization *p)
{
    if (!rep) return fct_error_set(FCT_ERR_INVALID, "report: no output struct");
    memset(rep, 0, sizeof *rep);
    if (!p) return fct_error_set(FCT_ERR_INVALID, "report: no polygonization");
    const fct_poly_opts *o = &p->opts;
    rep->eps = o->eps;
    rep->f_in = p->n_triangles;
    rep->v_out = p->n_vout;
    rep->polygon_space = p->polygon_space;
    rep->n_loops = p->n_loops;
    rep->n_regions = p->n_regions;
    uint32_t npoly = 0;
    for (uint32_t r = 0; r < p->n_regions; r++)
        npoly += p->region_loops[r + 1] > p->region_loops[r];
    rep->n_polygons = npoly;
    rep->n_closed_regions = p->n_regions - npoly;
    rep->n_holes = p->n_loops - npoly;
    rep->input_closed = p->input_closed;
    rep->rule = (int)o->rule;
    rep->place = (int)o->place;
    rep->smooth_normals = o->smooth_normals;
    rep->lsq_weight = o->lsq_weight;
    rep->dist = p->dist_abs;
    if (used_vertices(rep, p->mesh)) return FCT_ERR_NOMEM;
    measures(rep, p);
    plane_distances(rep, p);
    if (outer_loops(rep, p)) return FCT_ERR_NOMEM;
    rep->t_grow = p->t_grow;
    rep->t_boundary = p->t_boundary;
    rep->t_fit = p->t_fit;
    rep->t_place = p->t_place;
    return region_stats(p, rep);
}
