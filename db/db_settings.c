/* Settings: free-form key/value text, the generation, and the descriptor
 * parameters fixed by the first index (db_internal.h). */
#include "db_internal.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int fcti_setting_get(char *buf, size_t cap, int *found, fct_db *db, const char *key)
{
    sqlite3_stmt *s = NULL;
    int st = fcti_stmt(&s, db, FCTI_ST_SETTING_GET);
    if (st) return st;
    *found = 0;
    sqlite3_bind_text(s, 1, key, -1, SQLITE_STATIC);
    int rc = sqlite3_step(s);
    if (rc == SQLITE_ROW) {
        const char *v = (const char *)sqlite3_column_text(s, 0);
        int n = sqlite3_column_bytes(s, 0);
        /* A value cut to fit would be read as another value (a shorter
         * number, a params text missing its end): refuse it instead. */
        if ((size_t)n >= cap) {
            sqlite3_reset(s);
            return fct_error_set(FCT_ERR_LIMIT,
                                 "database '%s': setting '%s' is %d bytes long, more than the "
                                 "%zu this build reads",
                                 db->path, key, n, cap ? cap - 1 : 0);
        }
        memcpy(buf, v ? v : "", v ? (size_t)n + 1 : 1);
        *found = 1;
        rc = SQLITE_DONE;
    }
    sqlite3_reset(s);
    return rc == SQLITE_DONE ? 0 : fcti_sql_fail(db, rc, "reading settings");
}

int fcti_setting_get_i64(int64_t *out, int *found, fct_db *db, const char *key)
{
    char buf[64];
    int st = fcti_setting_get(buf, sizeof buf, found, db, key);
    if (st) return st;
    *out = 0;
    if (!*found) return 0;
    char *end = NULL;
    errno = 0;
    long long v = strtoll(buf, &end, 10);
    if (end == buf || *end || errno)
        return fct_error_set(FCT_ERR_DB,
                             "database '%s': setting '%s' is '%s', not an integer (corrupt?)",
                             db->path, key, buf);
    *out = v;
    return 0;
}

int fcti_setting_set(fct_db *db, const char *key, const char *value)
{
    sqlite3_stmt *s = NULL;
    int st = fcti_stmt(&s, db, FCTI_ST_SETTING_SET);
    if (st) return st;
    sqlite3_bind_text(s, 1, key, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 2, value, -1, SQLITE_STATIC);
    st = fcti_step_done(db, s, "writing settings");
    sqlite3_reset(s);
    return st;
}

int fct_db_setting_get(char *buf, size_t cap, int *found, fct_db *db, const char *key)
{
    int dummy;
    if (cap) buf[0] = '\0';
    if (!key) return fct_error_set(FCT_ERR_INVALID, "database '%s': no setting key", db->path);
    return fcti_setting_get(buf, cap, found ? found : &dummy, db, key);
}

int fct_db_setting_set(fct_db *db, const char *key, const char *value)
{
    if (!key || !value)
        return fct_error_set(FCT_ERR_INVALID, "database '%s': a setting needs a key and a value",
                             db->path);
    int own, st;
    if ((st = fcti_autotx_begin(db, &own))) return st;
    st = fcti_setting_set(db, key, value);
    return fcti_autotx_end(db, own, st);
}

int fct_db_generation(int64_t *gen, fct_db *db)
{
    int found = 0;
    return fcti_setting_get_i64(gen, &found, db, "generation");
}

/* "poly:1:dim,d2:1:dim" for every kind this build computes under p. */
static int kinds_text(const fct_desc_params *p, char *buf, size_t cap)
{
    size_t len = 0;
    buf[0] = '\0';
    for (int k = 1; k < 64; k++) {
        const char *name = fct_desc_kind_name((fct_desc_kind)k);
        if (!name) break;
        int n = snprintf(buf + len, cap - len, "%s%s:%u:%u", len ? "," : "", name,
                         fct_desc_version((fct_desc_kind)k), fct_desc_dim((fct_desc_kind)k, p));
        if (n < 0 || (size_t)n >= cap - len) return FCT_ERR_LIMIT;
        len += (size_t)n;
    }
    return 0;
}

int fct_db_params_get(fct_desc_params *p, fct_db *db)
{
    char buf[1024];
    int found = 0;
    int st = fcti_setting_get(buf, sizeof buf, &found, db, "params");
    if (st) return st;
    if (!found)
        return fct_error_set(FCT_ERR_NOTFOUND,
                             "database '%s' has no models yet (run facetdb index)", db->path);
    st = fct_desc_params_parse(p, buf);
    if (st) return fct_error_prefix(st, "database settings");
    return 0;
}

int fct_db_params_check_set(fct_db *db, const fct_desc_params *p)
{
    char want[1024], have[1024], kinds[1024], have_kinds[1024];
    int found = 0, st;
    /* What is stored must read back (fct_db_params_get parses it), or the
     * database could not be searched: a rule of 5 or a NaN eps is refused.
     * Levels are told apart by eps, so a repeat is refused too (it would
     * store every polygonization twice). */
    if ((st = fct_desc_params_check(p))) return st;
    if ((st = fct_desc_params_format(want, sizeof want, p))) return st;
    if (kinds_text(p, kinds, sizeof kinds))
        return fct_error_set(FCT_ERR_LIMIT, "too many descriptor kinds");
    int own;
    if ((st = fcti_autotx_begin(db, &own))) return st;
    if ((st = fcti_setting_get(have, sizeof have, &found, db, "params"))) goto done;
    if (!found) {
        if ((st = fcti_setting_set(db, "params", want))) goto done;
        if ((st = fcti_setting_set(db, "kinds", kinds))) goto done;
        char eps[256];
        size_t len = 0;
        eps[0] = '\0';
        for (uint32_t i = 0; i < p->n_eps && len < sizeof eps; i++)
            len +=
                (size_t)snprintf(eps + len, sizeof eps - len, "%s%.17g", i ? "," : "", p->eps[i]);
        st = fcti_setting_set(db, "eps", eps);
        goto done;
    }
    if (strcmp(have, want) != 0) {
        fct_desc_params hp;
        if (!fct_desc_params_parse(&hp, have) &&
            (hp.n_eps != p->n_eps || memcmp(hp.eps, p->eps, p->n_eps * sizeof(double))))
            st = fct_error_set(FCT_ERR_MISMATCH,
                               "database '%s' was indexed with other thresholds (%s); "
                               "use the same --eps, or a new database",
                               db->path, have);
        else
            st = fct_error_set(FCT_ERR_MISMATCH,
                               "database '%s' was indexed with other descriptor parameters "
                               "(%s, this build uses %s); re-index into a new database",
                               db->path, have, want);
        goto done;
    }
    if ((st = fcti_setting_get(have_kinds, sizeof have_kinds, &found, db, "kinds"))) goto done;
    if (found && strcmp(have_kinds, kinds) != 0)
        st = fct_error_set(FCT_ERR_MISMATCH,
                           "database '%s' holds descriptors %s but this build computes %s; "
                           "re-index into a new database",
                           db->path, have_kinds, kinds);
done:
    return fcti_autotx_end(db, own, st);
}
