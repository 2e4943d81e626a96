/* db_test_util.h - what the database tests share (tests/ only): scratch
 * database paths and synthetic entries. */
#ifndef DB_TEST_UTIL_H
#define DB_TEST_UTIL_H

#include "facet_db.h"
#include "fct_test.h"

#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static inline const char *tmp_db(char *buf, size_t cap, const char *name)
{
    fct_t_tmp_path(buf, cap, name);
    char side[4400];
    unlink(buf);
    snprintf(side, sizeof side, "%s-wal", buf);
    unlink(side);
    snprintf(side, sizeof side, "%s-shm", buf);
    unlink(side);
    for (int k = 1; fct_desc_kind_name((fct_desc_kind)k); k++) {
        fct_db_index_file(side, sizeof side, buf, (fct_desc_kind)k);
        unlink(side);
    }
    return buf;
}

/* ---- index ---------------------------------------------------------------- */

static inline int fill_random(fct_db *db, uint32_t n, uint64_t seed, fct_desc_kind *kind_out)
{
    fct_desc_params p;
    fct_desc_params_default(&p);
    if (fct_db_params_check_set(db, &p)) return -1;
    fct_desc_kind kind = (fct_desc_kind)1;
    uint32_t dim = fct_desc_dim(kind, &p);
    float *x = malloc(dim * sizeof *x);
    char path[64];
    uint64_t s = seed;
    if (fct_db_begin(db)) return -1;
    for (uint32_t i = 0; i < n; i++) {
        /* Clustered data, like descriptors of shape classes. */
        uint64_t c = i % 20, cs = c * 7 + 1;
        for (uint32_t j = 0; j < dim; j++)
            x[j] = (float)(fct_rand_unit(&cs) + 0.15 * fct_rand_unit(&s));
        fct_db_vector v = {kind, fct_desc_version(kind), dim, x};
        fct_db_entry e;
        memset(&e, 0, sizeof e);
        snprintf(path, sizeof path, "/synthetic/%u.off", i);
        e.model.path = path;
        e.model.name = path + 11;
        e.model.hash = fct_rand_next(&s);
        e.n_vectors = 1;
        e.vectors = &v;
        if (fct_db_put(NULL, NULL, db, &e)) return -1;
    }
    free(x);
    *kind_out = kind;
    return fct_db_commit(db);
}

#endif
