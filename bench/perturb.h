/* perturb.h - mesh perturbations for the descriptor robustness benchmark
 * (bench/ only): rigid+scale+reorder, midpoint remeshing, vertex-clustering
 * decimation and normal noise.  Each returns a new mesh in *out. */
#ifndef FACETDB_BENCH_PERTURB_H
#define FACETDB_BENCH_PERTURB_H

#include "facet_engine.h"

typedef enum perturb_kind {
    PERTURB_ROT = 0,  /* random rotation, scale in [0.5, 2], translation, shuffled order */
    PERTURB_REMESH,   /* every triangle split 1-to-4 at its edge midpoints, then shuffled */
    PERTURB_DECIMATE, /* vertex clustering on a grid sized for ~40 % of the faces */
    PERTURB_NOISE,    /* vertices moved along their normals, sigma 0.002 of the bbox diagonal */
    PERTURB_N
} perturb_kind;

const char *perturb_name(perturb_kind k);

/* Perturbed copy of m, deterministic for (m, kind, seed). */
int perturb_mesh(fct_mesh **out, const fct_mesh *m, perturb_kind kind, uint64_t seed);

#endif
