/* index.h - the units of facetdb index (private to cli/): the list of
 * files to index, the classes of a labels CSV, and the snapshot of what the
 * database held when the run began.  cmd_index.c drives them. */
#ifndef FACETDB_CLI_INDEX_H
#define FACETDB_CLI_INDEX_H

#include "facet_db.h"

#include <stddef.h>

/* ---- the file list (index_files.c) -------------------------------------- */

/* A growing list of malloc'ed strings. */
typedef struct strvec {
    char **s;
    size_t n, cap;
} strvec;

/* Append s (taken: freed here when it cannot be stored); -1 when s is NULL
 * or out of memory. */
int strvec_push(strvec *v, char *s);
void strvec_free(strvec *v);

/*
 * The mesh files named by paths[0..n): every regular file with a mesh
 * extension (.off .ply .obj .stl, any case) under each folder (recursive;
 * symbolic links to folders are not followed), and each file named, as
 * absolute paths, sorted, each once.  A path or folder that cannot be read
 * is reported on stderr and counted in *n_errors; *n_failed counts the
 * paths given that gave nothing for that reason.
 */
void index_collect_files(strvec *files, int *n_errors, int *n_failed, char *const *paths, int n);

/* ---- labels.csv (index_labels.c) ----------------------------------------- */

typedef struct label_row {
    char *abs;  /* resolved path of the file, or NULL */
    char *base; /* last component of the file field */
    char *label;
    char *field; /* the file as the row wrote it */
    size_t line; /* in the CSV */
    int used;    /* some file being indexed took its class */
} label_row;

typedef struct labels {
    label_row *r;
    size_t n;
    size_t *by_abs, n_abs;      /* rows with a resolved path, by path then line */
    size_t *by_base, n_base;    /* the others (bare or missing files), by name then line */
    size_t n_extra, extra_line; /* rows with columns after the class; the first */
} labels;

/* Read the 'file,class' rows of `csv` (a header row "file,..." is skipped;
 * file relative to the CSV's folder, or a bare name).  An empty class, a
 * row without one, or two classes for one file is FCT_ERR_PARSE naming the
 * lines.  Release with labels_free, also after a failure. */
int labels_load(labels *L, const char *csv);

/* The row that labels the file at `abs`: the one naming that very file,
 * else one naming a file of the same name that does not exist where the
 * row says (a bare name); NULL when none.  O(log rows). */
label_row *labels_find(const labels *L, const char *abs);

/* Mark as used every row that repeats a used one (same file, same class). */
void labels_share_use(labels *L);

void labels_free(labels *L);

/* ---- the database snapshot (index_snapshot.c) ---------------------------- */

/* The models stored when the run began, by path and by content hash. */
typedef struct snapshot {
    fct_db_models *m;
    size_t *by_path, *by_hash; /* indices into m->items */
    int *claimed;              /* a moved model may be claimed by one new path */
} snapshot;

/* Read every stored model of db into s.  Release with snapshot_free, also
 * after a failure. */
int snapshot_load(snapshot *s, fct_db *db);

/* The stored model with this path, or NULL. */
const fct_db_model *snapshot_path(const snapshot *s, const char *path);

/* A stored model with this hash whose file is gone, claimed (atomically: by
 * one caller only, from any thread) for a move; NULL when there is none. */
const fct_db_model *snapshot_claim_moved(snapshot *s, uint64_t hash);

void snapshot_free(snapshot *s);

#endif
