/* The per-model analysis shared by the database commands (facet_pipeline.h). */
#include "facet_pipeline.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

uint32_t fct_pipeline_kinds(fct_desc_kind *kinds, uint32_t cap)
{
    uint32_t n = 0;
    for (int k = 1; k < 32 && n < cap; k++)
        if (fct_desc_kind_name((fct_desc_kind)k)) kinds[n++] = (fct_desc_kind)k;
    return n;
}

/* Is kind k among those kind_mask asks for (0: every kind)? */
static int chosen(uint32_t kind_mask, fct_desc_kind k)
{
    return !kind_mask || (kind_mask >> k & 1u);
}

/* Every polygonization of the levels, its report and its signature
 * (levels[l]); each polygonization freed as soon as it is reported when
 * free_poly is set (no chosen kind reads them). */
static int make_levels(fct_pipeline_model *m, const char *name, const fct_desc_params *params,
                       int free_poly)
{
    int st;
    m->n_levels = params->n_eps;
    for (uint32_t l = 0; l < params->n_eps; l++) {
        fct_poly_opts o;
        fct_poly_opts_default(&o);
        o.eps = params->eps[l];
        if ((st = fct_poly_new(&m->poly[l], m->mesh, m->he, &o))) return fct_error_prefix(st, name);
        fct_db_level *lv = &m->levels[l];
        if ((st = fct_poly_report_get(&lv->report, m->poly[l]))) return fct_error_prefix(st, name);
        uint32_t n = fct_desc_signature(NULL, 0, m->poly[l]);
        m->sig[l] = malloc((n ? n : 1) * sizeof *m->sig[l]);
        if (!m->sig[l]) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
        lv->n_polygons = fct_desc_signature(m->sig[l], n, m->poly[l]);
        lv->polygons = m->sig[l];
        if (n && !lv->n_polygons) return fct_error_prefix(FCT_ERR_NOMEM, name); /* not "none" */
        if (free_poly) {
            fct_poly_free(m->poly[l]);
            m->poly[l] = NULL;
        }
    }
    return 0;
}

/* The vector of every chosen kind, from what is left of the analysis. */
static int make_vectors(fct_pipeline_model *m, const char *name, const fct_desc_params *params,
                        uint32_t kind_mask, int free_poly)
{
    fct_desc_kind kinds[FCT_PIPELINE_MAX_KINDS];
    uint32_t nk = fct_pipeline_kinds(kinds, FCT_PIPELINE_MAX_KINDS);
    uint32_t total = 0;
    for (uint32_t i = 0; i < nk; i++)
        if (chosen(kind_mask, kinds[i])) total += fct_desc_dim(kinds[i], params);
    m->vector_data = malloc((total ? total : 1) * sizeof(float));
    if (!m->vector_data) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    fct_desc_input in = {m->mesh, m->he, free_poly ? 0 : m->n_levels,
                         free_poly ? NULL : (const fct_polygonization *const *)m->poly};
    uint32_t off = 0;
    for (uint32_t i = 0; i < nk; i++) {
        if (!chosen(kind_mask, kinds[i])) continue;
        uint32_t dim = fct_desc_dim(kinds[i], params);
        const fct_db_vector *vp = fct_pipeline_vector(m, FCT_DESC_POLY);
        const fct_db_vector *vd = fct_pipeline_vector(m, FCT_DESC_D2);
        if (kinds[i] == FCT_DESC_COMBO && vp && vd && vp->dim + vd->dim == dim) {
            /* combo is the poly vector followed by the D2 vector times
             * d2_weight (facet_descriptor.h): assemble it rather than
             * polygonize and sample again (a third of index time).
             * tests/test_pipeline.c checks it equals fct_desc_compute. */
            float *o = m->vector_data + off;
            memcpy(o, vp->data, vp->dim * sizeof *o);
            for (uint32_t j = 0; j < vd->dim; j++)
                o[vp->dim + j] = (float)(vd->data[j] * params->d2_weight);
        } else {
            int r = fct_desc_compute(m->vector_data + off, dim, kinds[i], params, &in);
            if (r < 0) return fct_error_prefix(r, name);
        }
        m->vectors[m->n_vectors++] =
            (fct_db_vector){kinds[i], fct_desc_version(kinds[i]), dim, m->vector_data + off};
        off += dim;
    }
    return 0;
}

int fct_pipeline_analyse(fct_pipeline_model *m, const char *name, void *data, size_t size,
                         const fct_desc_params *params, uint32_t kind_mask, int keep_poly)
{
    memset(m, 0, sizeof *m);
    double t0 = fct_time_now();
    int st = fct_mesh_read_memory(&m->mesh, data, size, FCT_FMT_AUTO, name);
    /* The file's bytes are not needed past parsing: free them before the
     * polygonizations are made (a big file is as large as the mesh). */
    free(data);
    if (st) return st;
    fct_desc_kind kinds[FCT_PIPELINE_MAX_KINDS];
    uint32_t nk = fct_pipeline_kinds(kinds, FCT_PIPELINE_MAX_KINDS);
    unsigned reads = 0;
    for (uint32_t i = 0; i < nk; i++)
        if (chosen(kind_mask, kinds[i])) reads |= fct_desc_reads(kinds[i], params);
    /* Polygonizations the descriptors never read (the default poly kind
     * makes its own) go as soon as their report and signature exist, so
     * at most one is alive while the descriptors run theirs. */
    const int free_poly = !keep_poly && !(reads & FCT_DESC_READS_POLY);
    if ((st = fct_halfedge_new(&m->he, m->mesh))) return fct_error_prefix(st, name);
    fct_mesh_bbox(m->bbox_lo, m->bbox_hi, m->mesh);
    fct_mesh_area_volume(&m->area, &m->volume, m->mesh);
    double t1 = fct_time_now();
    m->t_read = t1 - t0;
    if ((st = make_levels(m, name, params, free_poly))) return st;
    /* The input volume is meaningful only for a closed mesh: the report
     * knows (NAN otherwise). */
    if (m->n_levels) m->volume = m->levels[0].report.volume_in;
    if (free_poly && !(reads & FCT_DESC_READS_HE)) {
        fct_halfedge_free(m->he);
        m->he = NULL;
    }
    double t2 = fct_time_now();
    m->t_poly = t2 - t1;
    if ((st = make_vectors(m, name, params, kind_mask, free_poly))) return st;
    m->t_desc = fct_time_now() - t2;
    if (!keep_poly)
        for (uint32_t l = 0; l < m->n_levels; l++) {
            fct_poly_free(m->poly[l]);
            m->poly[l] = NULL;
        }
    return 0;
}

int fct_pipeline_analyse_file(fct_pipeline_model *m, const char *path,
                              const fct_desc_params *params, uint32_t kind_mask, int keep_poly)
{
    void *data;
    size_t size;
    memset(m, 0, sizeof *m);
    int st = fct_file_read(&data, &size, path);
    if (st) return st;
    return fct_pipeline_analyse(m, path, data, size, params, kind_mask, keep_poly);
}

const fct_db_vector *fct_pipeline_vector(const fct_pipeline_model *m, fct_desc_kind k)
{
    for (uint32_t i = 0; i < m->n_vectors; i++)
        if (m->vectors[i].kind == k) return &m->vectors[i];
    return NULL;
}

void fct_pipeline_entry(fct_db_entry *e, const fct_pipeline_model *m)
{
    memset(e, 0, sizeof *e);
    e->model.n_vertices = m->mesh->n_vertices;
    e->model.n_faces = m->mesh->n_faces;
    e->model.n_triangles = m->mesh->n_triangles;
    e->model.area = m->area;
    e->model.volume = m->volume;
    memcpy(e->model.bbox_lo, m->bbox_lo, sizeof m->bbox_lo);
    memcpy(e->model.bbox_hi, m->bbox_hi, sizeof m->bbox_hi);
    e->n_levels = m->n_levels;
    e->levels = m->levels;
    e->n_vectors = m->n_vectors;
    e->vectors = m->vectors;
}

void fct_pipeline_release(fct_pipeline_model *m)
{
    if (!m) return;
    for (uint32_t l = 0; l < FCT_DESC_MAX_EPS; l++) {
        fct_poly_free(m->poly[l]);
        free(m->sig[l]);
    }
    fct_halfedge_free(m->he);
    fct_mesh_free(m->mesh);
    free(m->vector_data);
    memset(m, 0, sizeof *m);
}
