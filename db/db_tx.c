/* Transactions: write (BEGIN IMMEDIATE) and read snapshots, the commit
 * that bumps the generation when descriptor rows changed, and the implicit
 * transaction around a single write (db_internal.h). */
#include "db_internal.h"

#include <stdio.h>

int fct_db_begin(fct_db *db)
{
    if (db->tx) return fct_error_set(FCT_ERR_INVALID, "a transaction is already open");
    int st = fcti_exec(db, "BEGIN IMMEDIATE", "starting a write transaction");
    if (st) return st;
    db->tx = FCTI_TX_WRITE;
    db->dirty = 0;
    return 0;
}

int fct_db_begin_read(fct_db *db)
{
    if (db->tx) return fct_error_set(FCT_ERR_INVALID, "a transaction is already open");
    int st = fcti_exec(db, "BEGIN DEFERRED", "starting a read transaction");
    if (st) return st;
    /* A deferred transaction takes its snapshot at the first read: read now. */
    int64_t g;
    db->tx = FCTI_TX_READ;
    if ((st = fct_db_generation(&g, db))) {
        fct_db_rollback(db);
        return st;
    }
    return 0;
}

int fct_db_commit(fct_db *db)
{
    if (!db->tx) return 0;
    int st = 0;
    if (db->tx == FCTI_TX_WRITE && db->dirty) {
        int64_t g = 0;
        int found = 0;
        char buf[32];
        if ((st = fcti_setting_get_i64(&g, &found, db, "generation"))) goto done;
        snprintf(buf, sizeof buf, "%lld", (long long)(g + 1));
        if ((st = fcti_setting_set(db, "generation", buf))) goto done;
    }
    st = fcti_exec(db, "COMMIT", "committing");
done:
    if (st) sqlite3_exec(db->h, "ROLLBACK", NULL, NULL, NULL);
    db->tx = FCTI_TX_NONE;
    db->dirty = 0;
    return st;
}

int fct_db_rollback(fct_db *db)
{
    if (!db->tx) return 0;
    int rc = sqlite3_exec(db->h, "ROLLBACK", NULL, NULL, NULL);
    db->tx = FCTI_TX_NONE;
    db->dirty = 0;
    return rc == SQLITE_OK ? 0 : fcti_sql_fail(db, rc, "rolling back");
}

int fcti_autotx_begin(fct_db *db, int *own)
{
    *own = 0;
    if (db->tx == FCTI_TX_WRITE) return 0;
    if (db->tx == FCTI_TX_READ)
        return fct_error_set(FCT_ERR_INVALID, "write inside a read transaction");
    int st = fct_db_begin(db);
    if (!st) *own = 1;
    return st;
}

int fcti_autotx_end(fct_db *db, int own, int status)
{
    if (!own) return status;
    if (status) {
        fct_db_rollback(db);
        return status;
    }
    return fct_db_commit(db);
}
