/* pipeline.h - the per-model analysis shared by index, query, signature and
 * eval (private to cli/): read -> half-edge -> polygonize at each eps of the
 * descriptor parameters (paper defaults otherwise) -> reports, signatures
 * and descriptor vectors of every kind this build computes. */
#ifndef FACETDB_PIPELINE_H
#define FACETDB_PIPELINE_H

#include "facet_db.h"

#define FCT_PIPELINE_MAX_KINDS 16
/* kind_mask that computes no descriptor vector (kinds are < 31). */
#define FCT_PIPELINE_NO_VECTORS (1u << 31)

typedef struct fct_pipeline_model {
    fct_mesh *mesh;
    fct_halfedge *he;
    uint32_t n_levels;                        /* = params->n_eps */
    fct_polygonization *poly[FCT_DESC_MAX_EPS];
    fct_sig_polygon *sig[FCT_DESC_MAX_EPS];   /* area-sorted polygons per level */
    fct_db_level levels[FCT_DESC_MAX_EPS];    /* report + signature, ready for fct_db_put */
    uint32_t n_vectors;
    fct_db_vector vectors[FCT_PIPELINE_MAX_KINDS]; /* one per computed kind */
    float *vector_data;                        /* backing store of vectors[] */
    double area, volume, bbox_lo[3], bbox_hi[3];
    double t_read, t_poly, t_desc;             /* seconds */
} fct_pipeline_model;

/* Descriptor kinds this build computes, in kind order: fills kinds[0..cap)
 * and returns the count. */
uint32_t fct_pipeline_kinds(fct_desc_kind *kinds, uint32_t cap);

/*
 * Analyse the mesh file held in data[0..size) (`name` gives the format by
 * extension and appears in messages); takes data (malloc'ed) and frees it
 * once parsed, also on failure.  kind_mask: bit k set = compute kind k;
 * 0 = every kind.  With keep_poly 0 the polygonizations are freed once the
 * vectors exist (signatures and reports stay), or as soon as each is
 * reported when no chosen kind reads them, and then the half-edges too when
 * none reads those (fct_desc_reads).  Release with fct_pipeline_release,
 * also after a failure.
 */
int fct_pipeline_analyse(fct_pipeline_model *out, const char *name, void *data, size_t size,
                     const fct_desc_params *params, uint32_t kind_mask, int keep_poly);

/* Same, reading `path` first. */
int fct_pipeline_analyse_file(fct_pipeline_model *out, const char *path, const fct_desc_params *params,
                          uint32_t kind_mask, int keep_poly);

/* The vector of kind k, or NULL when it was not computed. */
const fct_db_vector *fct_pipeline_vector(const fct_pipeline_model *m, fct_desc_kind k);

/* Fill an entry for fct_db_put(vectors; borrowed from
 * m, NULL, model facts, levels); the caller sets path, name, label, hash, size and added. */
void fct_pipeline_entry(fct_db_entry *e, const fct_pipeline_model *m);

void fct_pipeline_release(fct_pipeline_model *m);



#endif
