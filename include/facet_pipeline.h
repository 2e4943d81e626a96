/*
 * facet_pipeline.h - the one public header of facetdb's pipeline module: the
 * analysis of one model that the database commands (index, query,
 * signature), the tests and the benchmarks share.  Read -> half-edges ->
 * polygonize at each eps of the descriptor parameters (the paper's options
 * otherwise) -> reports, signatures and the descriptor vector of every kind
 * this build computes, ready for fct_db_put.
 *
 * It reads db/'s public header (and through it descriptor/'s, engine/'s and
 * util's); it stores nothing itself.  Conventions as in facet_util.h.
 */
#ifndef FACET_PIPELINE_H
#define FACET_PIPELINE_H

#include "facet_db.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Most descriptor kinds a build computes. */
#define FCT_PIPELINE_MAX_KINDS 16
/* A kind_mask that computes no descriptor vector (kinds are < 31). */
#define FCT_PIPELINE_NO_VECTORS (1u << 31)

/* One analysed model.  The caller's struct, filled by fct_pipeline_analyse
 * and emptied by fct_pipeline_release; every pointer belongs to it. */
typedef struct fct_pipeline_model {
    fct_mesh *mesh;
    fct_halfedge *he;                           /* NULL once no kind needs it */
    uint32_t n_levels;                          /* = params->n_eps */
    fct_polygonization *poly[FCT_DESC_MAX_EPS]; /* NULL unless kept (keep_poly) */
    fct_sig_polygon *sig[FCT_DESC_MAX_EPS];     /* area-sorted polygons per level */
    fct_db_level levels[FCT_DESC_MAX_EPS];      /* report + signature, ready for fct_db_put */
    uint32_t n_vectors;
    fct_db_vector vectors[FCT_PIPELINE_MAX_KINDS]; /* one per computed kind */
    float *vector_data;                            /* backing store of vectors[] */
    double area, volume, bbox_lo[3], bbox_hi[3];
    double t_read, t_poly, t_desc; /* seconds */
} fct_pipeline_model;

/*
 * The descriptor kinds this build computes, in kind order.
 *
 * kinds  receives kinds[0 .. min(cap, count)); not NULL unless cap is 0.
 * Returns the count.
 */
uint32_t fct_pipeline_kinds(fct_desc_kind *kinds, uint32_t cap);

/*
 * Analyse the mesh file held in memory.  With keep_poly 0 the
 * polygonizations are freed once the vectors exist (signatures and reports
 * stay), or as soon as each is reported when no chosen kind reads them, and
 * then the half-edges too when none reads those (fct_desc_reads).
 *
 * out        the model, filled; release it with fct_pipeline_release, also
 *            after a failure.  Not NULL.
 * name       the file's name: gives the format by extension and appears in
 *            messages; may be NULL.
 * data       size bytes from malloc, taken: freed once parsed, also on
 *            failure.
 * params     the descriptor parameters (their eps list gives the levels);
 *            not NULL.
 * kind_mask  bit k set: compute kind k; 0: every kind;
 *            FCT_PIPELINE_NO_VECTORS: none.
 * Returns 0, or the errors of fct_mesh_read_memory, fct_halfedge_new,
 * fct_poly_new and fct_desc_compute, prefixed with name.  Cost: the read,
 * one polygonization per level and the descriptors, O(n) each.
 */
int fct_pipeline_analyse(fct_pipeline_model *out, const char *name, void *data, size_t size,
                         const fct_desc_params *params, uint32_t kind_mask, int keep_poly);

/* fct_pipeline_analyse of the file at `path` ("-": standard input; not
 * NULL), read with fct_file_read first. */
int fct_pipeline_analyse_file(fct_pipeline_model *out, const char *path,
                              const fct_desc_params *params, uint32_t kind_mask, int keep_poly);

/* The vector of kind k of m (not NULL), borrowed; NULL when it was not
 * computed. */
const fct_db_vector *fct_pipeline_vector(const fct_pipeline_model *m, fct_desc_kind k);

/* An entry for fct_db_put into *e (not NULL): the model's facts, levels and
 * vectors, borrowed from m (not NULL).  The caller sets path, name, label,
 * hash, size and added. */
void fct_pipeline_entry(fct_db_entry *e, const fct_pipeline_model *m);

/* Release what m holds and empty it (it may be analysed again).  m may be
 * NULL. */
void fct_pipeline_release(fct_pipeline_model *m);

#ifdef __cplusplus
}
#endif
#endif /* FACET_PIPELINE_H */
