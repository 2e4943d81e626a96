/* db_index_internal.h - shared by the nearest-neighbour index's sources
 * only (db_index.c: open and search; db_index_file.c: the index file;
 * db_flann.c: loading FLANN). */
#ifndef FACET_DB_INDEX_INTERNAL_H
#define FACET_DB_INDEX_INTERNAL_H

#include "db_internal.h"

#include <flann/flann.h>

struct fct_db_index {
    fct_db_vectors *v;
    fct_db_method method;
    flann_index_t fl;
    struct FLANNParameters fp;
};

/* The FLANN entry points used, typed from flann.h; valid once
 * fcti_flann_ready() returned 0. */
typedef struct fcti_flann {
    int ok;
    char why[300];
    __typeof__(&flann_set_distance_type) set_distance_type;
    __typeof__(&flann_build_index) build_index;
    __typeof__(&flann_save_index) save_index;
    __typeof__(&flann_load_index) load_index;
    __typeof__(&flann_free_index) free_index;
    __typeof__(&flann_find_nearest_neighbors_index) find_nn_index;
    const struct FLANNParameters *defaults;
} fcti_flann;
extern fcti_flann fcti_fl;

/* Load FLANN once per process (thread-safe); 0, or FCT_ERR_INDEX naming
 * the library. */
int fcti_flann_ready(void);

/* Verify the index file `file` against ix's vectors and db, and load it
 * into ix->fl.  Returns 0 when loaded; otherwise 1 with the reason in why
 * (cap bytes). */
int fcti_index_file_load(fct_db_index *ix, fct_db *db, const char *file, char *why, size_t cap);

/* Save ix's forest to `file` with its trailer, atomically (a temporary
 * name, fsync, rename); removes temporaries of dead processes first. */
int fcti_index_file_save(fct_db_index *ix, fct_db *db, const char *file);

/* Can a file be created beside `file`? */
int fcti_index_dir_writable(const char *file);

#endif
