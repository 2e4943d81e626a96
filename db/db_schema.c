/* The schema: its tables as migrations from one user_version to the next,
 * the check that a file is a facetdb database this build understands, the
 * upgrade on open, and the statements prepared once per handle
 * (db_internal.h). */
#include "db_internal.h"

#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static const char *const stmt_sql[FCTI_ST_COUNT] = {
    [FCTI_ST_SETTING_GET] = "SELECT value FROM settings WHERE key = ?1",
    [FCTI_ST_SETTING_SET] = "INSERT INTO settings(key, value) VALUES(?1, ?2) "
                            "ON CONFLICT(key) DO UPDATE SET value = excluded.value",
    [FCTI_ST_MODEL_BY_PATH] = "SELECT id FROM models WHERE path = ?1",
    [FCTI_ST_MODEL_INSERT] =
        "INSERT INTO models(path, name, label, hash, size, n_vertices, n_faces, n_triangles, "
        "area, volume, lo_x, lo_y, lo_z, hi_x, hi_y, hi_z, added) "
        "VALUES(?1,?2,?3,?4,?5,?6,?7,?8,?9,?10,?11,?12,?13,?14,?15,?16,?17)",
    [FCTI_ST_MODEL_UPDATE] =
        "UPDATE models SET path=?1, name=?2, label=?3, hash=?4, size=?5, n_vertices=?6, "
        "n_faces=?7, n_triangles=?8, area=?9, volume=?10, lo_x=?11, lo_y=?12, lo_z=?13, "
        "hi_x=?14, hi_y=?15, hi_z=?16, added=?17 WHERE id=?18",
    [FCTI_ST_MODEL_MOVE] = "UPDATE models SET path = ?1, name = ?2 WHERE id = ?3",
    [FCTI_ST_MODEL_LABEL] = "UPDATE models SET label = ?1 WHERE id = ?2",
    [FCTI_ST_MODEL_DELETE] = "DELETE FROM models WHERE id = ?1",
    [FCTI_ST_LEVEL_DELETE] = "DELETE FROM polygonizations WHERE model_id = ?1",
    [FCTI_ST_LEVEL_INSERT] =
        "INSERT INTO polygonizations(model_id, level, eps, v_in, f_in, v_out, n_polygons, "
        "polygon_space, n_loops, n_holes, area_in, area_out, dA_pct, volume_in, volume_out, "
        "dV_pct, compression) VALUES(?1,?2,?3,?4,?5,?6,?7,?8,?9,?10,?11,?12,?13,?14,?15,?16,?17)",
    [FCTI_ST_POLY_DELETE] = "DELETE FROM polygons WHERE model_id = ?1",
    [FCTI_ST_POLY_INSERT] =
        "INSERT INTO polygons(model_id, level, rank, area, area_share, perimeter, n_vertices, "
        "n_holes, n_triangles, compactness, elongation, nx, ny, nz, cx, cy, cz) "
        "VALUES(?1,?2,?3,?4,?5,?6,?7,?8,?9,?10,?11,?12,?13,?14,?15,?16,?17)",
    [FCTI_ST_DESC_DELETE] = "DELETE FROM descriptors WHERE model_id = ?1",
    [FCTI_ST_DESC_INSERT] = "INSERT INTO descriptors(model_id, kind, version, dim, data) "
                            "VALUES(?1, ?2, ?3, ?4, ?5)",
};

int fcti_stmt(sqlite3_stmt **out, fct_db *db, fcti_stmt_id id)
{
    if (!db->st[id]) {
        int rc = sqlite3_prepare_v3(db->h, stmt_sql[id], -1, SQLITE_PREPARE_PERSISTENT, &db->st[id],
                                    NULL);
        if (rc != SQLITE_OK) return fcti_sql_fail(db, rc, "preparing a statement");
    } else {
        sqlite3_reset(db->st[id]);
        sqlite3_clear_bindings(db->st[id]);
    }
    *out = db->st[id];
    return 0;
}

/* ---- tables and migrations ---------------------------------------------- */

/* migrations[v] brings a database from user_version v to v + 1. */
static const char *const migrations[FCT_DB_SCHEMA_VERSION] = {
    /* 0 -> 1: the first schema. */
    "CREATE TABLE settings(key TEXT PRIMARY KEY, value TEXT NOT NULL);"
    "CREATE TABLE models("
    " id INTEGER PRIMARY KEY,"
    " path TEXT NOT NULL UNIQUE,"
    " name TEXT NOT NULL,"
    " label TEXT,"
    " hash INTEGER NOT NULL," /* XXH64 as a signed 64-bit integer */
    " size INTEGER NOT NULL,"
    " n_vertices INTEGER NOT NULL, n_faces INTEGER NOT NULL, n_triangles INTEGER NOT NULL,"
    " area REAL, volume REAL,"
    " lo_x REAL, lo_y REAL, lo_z REAL, hi_x REAL, hi_y REAL, hi_z REAL,"
    " added REAL NOT NULL);"
    "CREATE INDEX models_hash ON models(hash);"
    "CREATE TABLE polygonizations("
    " model_id INTEGER NOT NULL REFERENCES models(id) ON DELETE CASCADE,"
    " level INTEGER NOT NULL," /* index into the settings' eps list */
    " eps REAL NOT NULL,"
    " v_in INTEGER, f_in INTEGER, v_out INTEGER, n_polygons INTEGER, polygon_space INTEGER,"
    " n_loops INTEGER, n_holes INTEGER, area_in REAL, area_out REAL, dA_pct REAL,"
    " volume_in REAL, volume_out REAL, dV_pct REAL, compression REAL,"
    " PRIMARY KEY(model_id, level)) WITHOUT ROWID;"
    "CREATE TABLE polygons("
    " model_id INTEGER NOT NULL REFERENCES models(id) ON DELETE CASCADE,"
    " level INTEGER NOT NULL, rank INTEGER NOT NULL,"
    " area REAL, area_share REAL, perimeter REAL, n_vertices INTEGER, n_holes INTEGER,"
    " n_triangles INTEGER, compactness REAL, elongation REAL,"
    " nx REAL, ny REAL, nz REAL, cx REAL, cy REAL, cz REAL,"
    " PRIMARY KEY(model_id, level, rank)) WITHOUT ROWID;"
    "CREATE TABLE descriptors("
    " model_id INTEGER NOT NULL REFERENCES models(id) ON DELETE CASCADE,"
    " kind TEXT NOT NULL, version INTEGER NOT NULL, dim INTEGER NOT NULL,"
    " data BLOB NOT NULL," /* dim little-endian float32 */
    /* A rowid table: WITHOUT ROWID rows this large spill to one overflow
     * page each, which multiplies the file size and the load time. */
    " PRIMARY KEY(kind, model_id));",
};

static int read_user_version(fct_db *db, int *v)
{
    int64_t x = 0;
    int st = fcti_scalar(&x, db, "PRAGMA user_version", "reading the schema version");
    *v = (int)x;
    return st;
}

static uint64_t random_uid(void)
{
    uint64_t v = 0;
    int fd = open("/dev/urandom", O_RDONLY);
    if (fd >= 0) {
        if (read(fd, &v, sizeof v) != (ssize_t)sizeof v) v = 0;
        close(fd);
    }
    if (!v) {
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        uint64_t s =
            (uint64_t)ts.tv_sec * 1000000007ull ^ (uint64_t)ts.tv_nsec ^ (uint64_t)getpid() << 32;
        v = fct_rand_next(&s);
    }
    return v ? v : 1;
}

static int migrate(fct_db *db, int from)
{
    int st = fcti_exec(db, "BEGIN IMMEDIATE",
                       from == 0 ? "creating the schema" : "starting the schema upgrade");
    if (st) return st;
    /* Re-read under the write lock: another process may have migrated. */
    int v = from;
    if ((st = read_user_version(db, &v))) goto done;
    for (; v < FCT_DB_SCHEMA_VERSION; v++) {
        if ((st = fcti_exec(db, migrations[v], "upgrading the schema"))) goto done;
        if (v == 0) {
            char buf[32];
            snprintf(buf, sizeof buf, "%016llx", (unsigned long long)random_uid());
            if ((st = fcti_setting_set(db, "uid", buf))) goto done;
            if ((st = fcti_setting_set(db, "generation", "0"))) goto done;
            snprintf(buf, sizeof buf, "%.0f", (double)time(NULL));
            if ((st = fcti_setting_set(db, "created", buf))) goto done;
        }
    }
    char pragma[64];
    snprintf(pragma, sizeof pragma, "PRAGMA user_version = %d", FCT_DB_SCHEMA_VERSION);
    if ((st = fcti_exec(db, pragma, "writing the schema version"))) goto done;
    st = fcti_exec(db, "COMMIT", "committing the schema upgrade");
done:
    if (st) sqlite3_exec(db->h, "ROLLBACK", NULL, NULL, NULL);
    return st;
}

/* ---- the check on open ---------------------------------------------------- */

int fcti_schema_probe(fct_db *db, int64_t *probe)
{
    /* Version and table count from one snapshot: read apart, a schema
     * another process commits in between would look foreign. */
    return fcti_scalar(probe, db,
                       "SELECT (SELECT user_version FROM pragma_user_version) * 4294967296 + "
                       "(SELECT count(*) FROM sqlite_master) * 8 + "
                       "(SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name IN "
                       "('settings', 'models', 'polygonizations', 'polygons', 'descriptors'))",
                       "reading the schema version");
}

int fcti_schema_check(fct_db *db, int64_t probe, int *version)
{
    const char *path = db->path;
    /* user_version may be negative (another program's): split by
     * division, not by a shift of a negative number. */
    int64_t low = probe & 0xffffffff;
    int v = (int)((probe - low) / 4294967296);
    int64_t n_tables = low >> 3;
    int own_tables = (int)(low & 7);
    *version = v;
    if (v < 0)
        return fct_error_set(FCT_ERR_DB,
                             "database '%s' has schema version %d, which no facetdb writes: not "
                             "a facetdb database, or corrupt",
                             path, v);
    if (v >= 1 && v <= FCT_DB_SCHEMA_VERSION && own_tables != 5)
        return fct_error_set(FCT_ERR_DB,
                             "database '%s' says schema version %d but lacks facetdb's tables: "
                             "not a facetdb database, or corrupt",
                             path, v);
    if (v > FCT_DB_SCHEMA_VERSION)
        return fct_error_set(FCT_ERR_VERSION,
                             "database '%s' has schema version %d, newer than this facetdb "
                             "(%s) understands (%d): use a newer facetdb",
                             path, v, FCT_VERSION_STRING, FCT_DB_SCHEMA_VERSION);
    if (v == 0 && n_tables > 0)
        return fct_error_set(FCT_ERR_DB,
                             "database '%s' is an SQLite file of another application, not a "
                             "facetdb database",
                             path);
    if (v == 0 && !(db->flags & FCT_DB_CREATE)) /* before WAL: it would write the file */
        return fct_error_set(FCT_ERR_DB, "database '%s' is empty (not indexed yet)", path);
    return 0;
}

int fcti_schema_upgrade(fct_db *db, int version)
{
    if (version >= FCT_DB_SCHEMA_VERSION) return 0;
    if (db->flags & FCT_DB_READONLY)
        return fct_error_set(FCT_ERR_VERSION,
                             "database '%s' has an old schema: open it once for writing "
                             "(facetdb index) to upgrade it",
                             db->path);
    return migrate(db, version);
}
