/* Loading every vector of one descriptor kind, with model ids and labels, in
 * one read snapshot (the data the index and `eval` work on). */
#include "db_internal.h"

#include <stdlib.h>
#include <string.h>

void fct_db_vectors_free(fct_db_vectors *v)
{
    if (!v) return;
    for (uint32_t i = 0; i < v->n_labels; i++) free(v->label_names[i]);
    free(v->label_names);
    free(v->data);
    free(v->ids);
    free(v->labels);
    free(v);
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Replace per-row label strings by class indices into a sorted unique list. */
static int index_labels(fct_db_vectors *v, char **row_label)
{
    size_t n_lab = 0;
    char **names = malloc((v->n ? v->n : 1) * sizeof *names);
    if (!names) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < v->n; i++)
        if (row_label[i]) names[n_lab++] = row_label[i];
    qsort(names, n_lab, sizeof *names, cmp_str);
    size_t u = 0;
    for (size_t i = 0; i < n_lab; i++)
        if (u == 0 || strcmp(names[u - 1], names[i])) names[u++] = names[i];
    v->label_names = calloc(u ? u : 1, sizeof *v->label_names);
    if (!v->label_names) {
        free(names);
        return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    }
    for (size_t i = 0; i < u; i++) {
        v->label_names[i] = strdup(names[i]);
        if (!v->label_names[i]) {
            free(names);
            return fct_error_set(FCT_ERR_NOMEM, "out of memory");
        }
        v->n_labels = (uint32_t)(i + 1);
    }
    for (size_t i = 0; i < v->n; i++) {
        v->labels[i] = FCT_NONE;
        if (!row_label[i]) continue;
        char **hit = bsearch(&row_label[i], names, u, sizeof *names, cmp_str);
        if (hit) v->labels[i] = (uint32_t)(hit - names);
    }
    free(names);
    return 0;
}

int fcti_vectors_count(int64_t *count, fct_db *db, fct_desc_kind kind)
{
    const char *name = fct_desc_kind_name(kind);
    if (!name) return fct_error_set(FCT_ERR_INVALID, "unknown descriptor kind %d", (int)kind);
    sqlite3_stmt *s = NULL;
    *count = 0;
    int rc =
        sqlite3_prepare_v2(db->h, "SELECT count(*) FROM descriptors WHERE kind = ?1", -1, &s, NULL);
    if (rc == SQLITE_OK) {
        sqlite3_bind_text(s, 1, name, -1, SQLITE_STATIC);
        rc = sqlite3_step(s);
        if (rc == SQLITE_ROW) *count = sqlite3_column_int64(s, 0), rc = SQLITE_OK;
    }
    sqlite3_finalize(s);
    return rc == SQLITE_OK ? 0 : fcti_sql_fail(db, rc, "counting descriptors");
}

/* Read every row of `kind` into v (room for cap rows: the count just
 * read in the same snapshot), each row's label into row_label. */
static int read_rows(fct_db_vectors *v, char **row_label, size_t cap, fct_db *db, const char *name)
{
    sqlite3_stmt *s = NULL;
    int st = 0;
    int rc = sqlite3_prepare_v2(db->h,
                                "SELECT d.model_id, d.version, d.dim, d.data, m.label FROM "
                                "descriptors d JOIN models m ON m.id = d.model_id WHERE d.kind = "
                                "?1 ORDER BY d.model_id",
                                -1, &s, NULL);
    if (rc != SQLITE_OK) return fcti_sql_fail(db, rc, "reading descriptors");
    sqlite3_bind_text(s, 1, name, -1, SQLITE_STATIC);
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        int64_t id = sqlite3_column_int64(s, 0);
        uint32_t ver = (uint32_t)sqlite3_column_int64(s, 1);
        uint32_t dim = (uint32_t)sqlite3_column_int64(s, 2);
        const void *blob = sqlite3_column_blob(s, 3);
        int bytes = sqlite3_column_bytes(s, 3);
        if (ver != v->version || dim != v->dim) {
            st = fct_error_set(FCT_ERR_MISMATCH,
                               "database '%s': model %lld has a '%s' vector of version %u, "
                               "dimension %u; this build computes version %u, dimension %u: "
                               "re-index into a new database",
                               db->path, (long long)id, name, ver, dim, v->version, v->dim);
            goto done;
        }
        if (v->n >= cap || bytes != (int)(dim * sizeof(float))) {
            st = fct_error_set(FCT_ERR_DB, "database '%s': model %lld: malformed '%s' vector",
                               db->path, (long long)id, name);
            goto done;
        }
        if (dim) memcpy(v->data + v->n * dim, blob, (size_t)bytes);
        v->ids[v->n] = id;
        const unsigned char *lab = sqlite3_column_text(s, 4);
        if (lab && !(row_label[v->n] = strdup((const char *)lab))) {
            st = fct_error_set(FCT_ERR_NOMEM, "out of memory");
            goto done;
        }
        v->n++;
    }
    if (rc != SQLITE_DONE) st = fcti_sql_fail(db, rc, "reading descriptors");
done:
    sqlite3_finalize(s);
    return st;
}

int fct_db_vectors_new(fct_db_vectors **out, fct_db *db, fct_desc_kind kind)
{
    *out = NULL;
    const char *name = fct_desc_kind_name(kind);
    if (!name) return fct_error_set(FCT_ERR_INVALID, "unknown descriptor kind %d", (int)kind);
    fct_db_vectors *v = calloc(1, sizeof *v);
    char **row_label = NULL;
    int own_read = 0, st = 0;
    int64_t count = 0;
    size_t cap = 0;
    if (!v) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    v->kind = kind;
    v->version = fct_desc_version(kind);
    fct_desc_params p;
    if ((st = fct_db_params_get(&p, db))) goto done;
    v->dim = fct_desc_dim(kind, &p);
    if (!db->tx) {
        if ((st = fct_db_begin_read(db))) goto done;
        own_read = 1;
    }
    if ((st = fct_db_generation(&v->generation, db))) goto done;
    if ((st = fcti_vectors_count(&count, db, kind))) goto done;
    cap = (size_t)count ? (size_t)count : 1;
    v->data = malloc(cap * v->dim * sizeof(float) + 1);
    v->ids = malloc(cap * sizeof *v->ids);
    v->labels = malloc(cap * sizeof *v->labels);
    row_label = calloc(cap, sizeof *row_label);
    if (!v->data || !v->ids || !v->labels || !row_label) {
        st = fct_error_set(FCT_ERR_NOMEM, "out of memory for %lld vectors", (long long)count);
        goto done;
    }
    if ((st = read_rows(v, row_label, cap, db, name))) goto done;
    st = index_labels(v, row_label);
done:
    if (own_read) fct_db_commit(db);
    if (row_label)
        for (size_t i = 0; i < cap; i++) free(row_label[i]);
    free(row_label);
    if (st) {
        fct_db_vectors_free(v);
        return st;
    }
    *out = v;
    return 0;
}
