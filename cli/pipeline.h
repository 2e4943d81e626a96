/* pipeline.h - the per-model analysis shared by index, query, signature and
 * eval (private to cli/): read -> half-edge -> polygonize at each eps of the
 * descriptor parameters (paper defaults otherwise) -> reports, signatures
 * and descriptor vectors of every kind this build computes. */
#ifndef FACETDB_PIPELINE_H
#define FACETDB_PIPELINE_H

#include "facet_db.h"

#define PIPELINE_MAX_KINDS 16
/* kind_mask that computes no descriptor vector (kinds are < 31). */
#define PIPELINE_NO_VECTORS (1u << 31)

typedef struct pipeline_model {
    fct_mesh *mesh;
    fct_halfedge *he;
    uint32_t n_levels;                        /* = params->n_eps */
    fct_polygonization *poly[FCT_DESC_MAX_EPS];
    fct_sig_polygon *sig[FCT_DESC_MAX_EPS];   /* area-sorted polygons per level */
    fct_db_level levels[FCT_DESC_MAX_EPS];    /* report + signature, ready for fct_db_put */
    uint32_t n_vectors;
    fct_db_vector vectors[PIPELINE_MAX_KINDS]; /* one per computed kind */
    float *vector_data;                        /* backing store of vectors[] */
    double area, volume, bbox_lo[3], bbox_hi[3];
    double t_read, t_poly, t_desc;             /* seconds */
} pipeline_model;

/* Descriptor kinds this build computes, in kind order: fills kinds[0..cap)
 * and returns the count. */
uint32_t pipeline_kinds(fct_desc_kind *kinds, uint32_t cap);

/* Read a whole file into a malloc'ed buffer ("-" = standard input). */
int pipeline_read_file(const char *path, void **data, size_t *size);

/*
 * Analyse the mesh file held in data[0..size) (`name` gives the format by
 * extension and appears in messages); takes data (malloc'ed) and frees it
 * once parsed, also on failure.  kind_mask: bit k set = compute kind k;
 * 0 = every kind.  With keep_poly 0 the polygonizations are freed once the
 * vectors exist (signatures and reports stay), or as soon as each is
 * reported when no chosen kind reads them, and then the half-edges too when
 * none reads those (fct_desc_reads).  Release with pipeline_model_release,
 * also after a failure.
 */
int pipeline_analyse(pipeline_model *out, const char *name, void *data, size_t size,
                     const fct_desc_params *params, uint32_t kind_mask, int keep_poly);

/* Same, reading `path` first. */
int pipeline_analyse_file(pipeline_model *out, const char *path, const fct_desc_params *params,
                          uint32_t kind_mask, int keep_poly);

/* The vector of kind k, or NULL when it was not computed. */
const fct_db_vector *pipeline_vector(const pipeline_model *m, fct_desc_kind k);

/* Fill an entry for fct_db_put (model facts, levels, vectors; borrowed from
 * m); the caller sets path, name, label, hash, size and added. */
void pipeline_entry(const pipeline_model *m, fct_db_entry *e);

void pipeline_model_release(pipeline_model *m);



/* Open a database for a command and print the error on failure (returns
 * CLI_OK or CLI_FAIL). */
int pipeline_open_db(fct_db **db, const char *path, unsigned flags);

/* The model with `id`, or NULL (printed error); free with fct_db_models_free. */
fct_db_models *pipeline_model_get(fct_db *db, int64_t id);
#endif
