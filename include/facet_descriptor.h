/*
 * facet_descriptor.h - the one public header of facetdb's descriptor module.
 *
 * Turns a model's polygonizations (engine/) into
 *  - a polygon-size signature: its polygons in decreasing order of area with
 *    their shape numbers, and
 *  - fixed-length float vectors of a named kind and version, compared with a
 *    distance the kind is designed for (L1 for every kind here),
 * and scores retrieval with the Princeton Shape Benchmark's measures.
 * It reads only engine/'s public header; it knows nothing of SQLite or FLANN.
 * Conventions as in facet_util.h and facet_engine.h (0 or negative
 * fct_status, per-thread message, what is written comes first, numeric
 * kernels write into buffers the caller sized).
 */
#ifndef FACET_DESCRIPTOR_H
#define FACET_DESCRIPTOR_H

#include "facet_engine.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Signature ----------------------------------------------------------- */

typedef struct fct_sig_polygon {
    uint32_t rank;        /* 0 = largest */
    uint32_t region;      /* region id in the polygonization */
    double area;          /* area of the region's input triangles */
    double area_share;    /* area / total area */
    double perimeter;     /* length of all its loops (output vertices) */
    uint32_t n_vertices;  /* boundary vertices over all loops (its share of P_s) */
    uint32_t n_holes;     /* loops beyond the outer one */
    uint32_t n_triangles; /* input triangles merged into it */
    double compactness;   /* 4 pi area / perimeter^2, 1 for a disc; 0 when no boundary */
    double elongation;    /* 1 - sqrt(l2 / l1) of the in-plane covariance of its
                             area (second moments of its loops, holes subtracted,
                             in its plane): 0 round, -> 1 long; 0 when no boundary */
    double normal[3];     /* unit mean normal */
    double centroid[3];   /* area-weighted centroid */
} fct_sig_polygon;

/*
 * The polygon-size signature: the polygons of a polygonization in
 * decreasing order of area (ties by region id, so the order is
 * deterministic).
 *
 * out  receives out[0 .. min(cap, regions)); may be NULL when cap is 0.
 * p    not NULL.
 * Returns the number of regions, which may exceed cap (call with cap 0 to
 * size).  0 with an FCT_ERR_NOMEM message when the scratch block of
 * min(cap, regions) entries cannot be allocated, which a caller tells from
 * "no regions" by the count at cap 0 (never 0 then).  Cost:
 * O(R log R + n).
 */
uint32_t fct_desc_signature(fct_sig_polygon *out, uint32_t cap, const fct_polygonization *p);

/* ---- Descriptor vectors -------------------------------------------------- */

typedef enum fct_desc_kind {
    FCT_DESC_POLY = 1, /* blocks built from the area-sorted polygons (see docs/descriptor.md) */
    FCT_DESC_D2 = 2,   /* D2 shape distribution, Osada et al. 2002 (baseline) */
    FCT_DESC_COMBO = 3 /* poly blocks followed by the D2 histogram scaled by d2_weight */
} fct_desc_kind;

/* Number of kinds; kinds are 1 .. FCT_DESC_N_KINDS. */
#define FCT_DESC_N_KINDS 3

#define FCT_DESC_MAX_EPS 8

/* Parameters that shape a descriptor; stored with every vector so a query
 * can use the same ones and a change is detected. */
typedef struct fct_desc_params {
    uint32_t n_eps;               /* polygonizations the descriptor expects */
    double eps[FCT_DESC_MAX_EPS]; /* their thresholds, in this order */
    uint32_t d2_samples;          /* D2: point pairs */
    uint32_t d2_bins;             /* D2: histogram bins */
    uint64_t seed;                /* D2: sampler seed (fixed: deterministic vectors) */
    double d2_weight;             /* combo: weight of the D2 block against the poly blocks */
    uint32_t smooth;              /* poly: normal-filter rounds before growth; with rule,
                                     smooth and taubin 0 the vectors use in->poly, otherwise
                                     the descriptor polygonizes in->mesh itself at each eps */
    uint32_t rule;                /* poly: growth rule of its own polygonizations
                                     (fct_grow_rule: 0 base face, 1 mean normal) */
    uint32_t taubin;              /* poly: rounds of Taubin smoothing of a copy of the
                                     mesh that its own polygonizations grow on (0: none) */
} fct_desc_params;

/*
 * The defaults into *p (not NULL): eps 0.985, 0.945, 0.905; D2 with 2^19
 * pairs, 64 bins and a fixed seed; combo D2 weight 2; poly from its own
 * polygonizations of a copy of the mesh smoothed by 10 Taubin rounds, with
 * 2 rounds of normal filtering and the mean-normal rule (robust to noise
 * and face order; docs/descriptor.md says why).
 */
void fct_desc_params_default(fct_desc_params *p);

/*
 * Check every field of p (not NULL) against the ranges its text form
 * accepts: 1 to FCT_DESC_MAX_EPS thresholds, each finite, in [-1, 1] and
 * given once; d2_samples 2 .. 2^26; d2_bins 2 .. 4096; d2_weight finite
 * and >= 0; smooth and taubin <= 1000; rule 0 or 1.  fct_desc_compute and
 * fct_db_params_check_set call it.
 *
 * Returns 0, or FCT_ERR_INVALID naming the field.
 */
int fct_desc_params_check(const fct_desc_params *p);

/*
 * The canonical text form of p ("eps=0.985,0.945,0.905;d2_samples=...").
 *
 * buf  receives it, NUL-terminated, in cap bytes; not NULL.
 * p    not NULL.
 * Returns 0, or FCT_ERR_LIMIT when cap is too small.
 */
int fct_desc_params_format(char *buf, size_t cap, const fct_desc_params *p);

/*
 * Parse the canonical text form into *p (not NULL).
 *
 * text  not NULL; keys in any order, missing ones at their defaults.
 * Returns 0, or FCT_ERR_INVALID naming an unknown key or a bad value.
 */
int fct_desc_params_parse(fct_desc_params *p, const char *text);

/* The kind's constant name ("poly", "d2", "combo"); NULL for an unknown
 * kind. */
const char *fct_desc_kind_name(fct_desc_kind k);

/* The kind named `name` (not NULL) into *out (not NULL).  Returns 0, or
 * FCT_ERR_INVALID naming the known kinds. */
int fct_desc_kind_parse(fct_desc_kind *out, const char *name);

/* The version of the kind's encoding, bumped whenever its vectors change;
 * 0 for an unknown kind. */
uint32_t fct_desc_version(fct_desc_kind k);

/* The length of the kind's vectors under p; 0 for an unknown kind, a NULL
 * p, or parameters fct_desc_params_check refuses. */
uint32_t fct_desc_dim(fct_desc_kind k, const fct_desc_params *p);

/* What a descriptor is computed from.  poly[i] is the polygonization at
 * params->eps[i] (paper rule, default options) of `mesh`; kinds that need no
 * polygons (D2) ignore poly.  `he` may be NULL for kinds that do not use it. */
typedef struct fct_desc_input {
    const fct_mesh *mesh;
    const fct_halfedge *he;
    uint32_t n_poly;
    const fct_polygonization *const *poly;
} fct_desc_input;

/* What fct_desc_compute reads of its input, as bits. */
enum {
    FCT_DESC_READS_POLY = 1u, /* in->poly: the paper-mode polygonizations */
    FCT_DESC_READS_HE = 2u    /* in->he, when given (else the kind builds its own) */
};

/* Which parts of fct_desc_input kind k reads under params p (FCT_DESC_READS_*
 * bits; the mesh is always read), so a caller can free the polygonizations
 * or the half-edges before computing vectors that never look at them.  0
 * for an unknown kind or a NULL p. */
unsigned fct_desc_reads(fct_desc_kind k, const fct_desc_params *p);

/*
 * Compute the kind's vector.  Deterministic for the same input.
 *
 * out     receives out[0 .. dim); cap floats.  Not NULL.
 * k       the kind.
 * params  not NULL; must pass fct_desc_params_check.
 * in      not NULL; what fct_desc_reads says the kind reads must be there.
 * Returns the dimension, or FCT_ERR_LIMIT when cap < dim, FCT_ERR_INVALID
 * when params fail the check or the input does not match them (a
 * polygonization of another mesh, or at another eps than params->eps[i]),
 * FCT_ERR_NOMEM.  Cost: the kind's own polygonizations (poly, combo) and
 * D2's sampling, O(n) each.
 */
int fct_desc_compute(float *out, uint32_t cap, fct_desc_kind k, const fct_desc_params *params,
                     const fct_desc_input *in);

/* The distance between two vectors a and b (dim floats each, not NULL) of
 * kind k: L1 for every kind.  Cost: O(dim). */
float fct_desc_distance(fct_desc_kind k, const float *a, const float *b, uint32_t dim);

/* ---- Retrieval evaluation (Princeton Shape Benchmark, psbTable definitions) --- */

typedef struct fct_eval_scores {
    double nn;  /* nearest neighbour: top match in the query's class */
    double ft;  /* first tier: hits in the top |C|-1, over |C|-1 */
    double st;  /* second tier: hits in the top 2(|C|-1), over |C|-1 */
    double em;  /* E-measure over the top min(32, n - 1) (psbTable) */
    double dcg; /* discounted cumulative gain, normalised by the ideal */
    double map; /* mean average precision */
} fct_eval_scores;

typedef struct fct_eval {
    uint32_t n_models;
    uint32_t n_classes;
    fct_eval_scores micro;      /* mean over queries (models of classes of two or more) */
    fct_eval_scores macro;      /* mean over classes of two or more of the per-class means */
    fct_eval_scores *per_class; /* n_classes entries; all NaN for a class of one model */
    uint32_t *class_size;       /* n_classes entries */
    uint32_t *nearest;          /* n_models: index of each query's top match */
} fct_eval;

/*
 * Leave-one-out evaluation of a distance matrix.  Ties in distance are
 * broken by index.  Classes of one model are skipped as queries: their
 * per_class scores are NaN and neither mean counts them.
 *
 * out        receives the scores and their arrays, to release with one
 *            fct_eval_free; NULL on failure.  Not NULL.
 * dist       n x n floats, row = query; the diagonal is ignored.
 * labels     n class ids in [0, n_classes).
 * Returns 0; FCT_ERR_INVALID for a NULL dist or labels, n < 2, a label out
 * of range or no class of two models; FCT_ERR_NOMEM.  Cost: O(n^2 log n).
 */
int fct_eval_new(fct_eval **out, const float *dist, const uint32_t *labels, uint32_t n,
                 uint32_t n_classes);

/* Release an evaluation and its arrays.  r may be NULL. */
void fct_eval_free(fct_eval *r);

/*
 * Write an n x n distance matrix as the binary matrix psbTable reads
 * (row-major float32, native byte order).
 *
 * path  the file, replaced; NULL or "" is FCT_ERR_INVALID.
 * dist  n * n floats; not NULL.
 * Returns 0, FCT_ERR_INVALID or FCT_ERR_IO naming the file.
 */
int fct_eval_write_matrix(const char *path, const float *dist, uint32_t n);

/*
 * Write a Princeton Shape Benchmark class file: "PSB 1", "numClasses
 * numModels", then per class a blank line, "name parent count" (parent
 * "0") and the ids of its models, one a line.  Names that would read back
 * alike ("a b" and "a_b", an unnamed class 1 and one named "class1") stay
 * apart: the later class gets "_<c>" appended.
 *
 * path         the file, replaced; NULL or "" is FCT_ERR_INVALID.
 * labels       n class ids in [0, n_classes): model i's class; not NULL.
 * class_names  n_classes names, written with every blank (space, tab,
 *              newline, CR, VT, FF) as '_'; NULL or "" entries, or a NULL
 *              array, give "class<c>".
 * ids          n model ids; NULL: model i has id i.
 * Returns 0, FCT_ERR_INVALID (a label out of range), FCT_ERR_IO or
 * FCT_ERR_NOMEM.
 */
int fct_eval_write_cla(const char *path, const uint32_t *labels, uint32_t n, uint32_t n_classes,
                       const char *const *class_names, const uint32_t *ids);

#ifdef __cplusplus
}
#endif
#endif /* FACET_DESCRIPTOR_H */
