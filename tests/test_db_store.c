/* The SQLite store (db/db_open.c, db_schema.c, db_store.c, db_settings.c,
 * db_tx.c) without the engine: open errors, models put and read back (odd
 * paths included), replacement, generations, settings mismatch, schema
 * version refusal, corrupt files, and readers without write access. */
#include "db_test_util.h"
#include "facet_db.h"
#include "fct_test.h"

#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static void test_open_errors(void)
{
    char path[4200];
    fct_db *db = NULL;
    tmp_db(path, sizeof path, "store_missing.db");
    CHECK_EQ_INT(fct_db_open(&db, path, 0), FCT_ERR_NOTFOUND);
    CHECK(db == NULL);
    CHECK_STR_CONTAINS(fct_last_error(), "does not exist");

    tmp_db(path, sizeof path, "store_garbage.db");
    FILE *fp = fopen(path, "wb");
    for (int i = 0; i < 8192; i++) fputc((i * 7919) & 0xff, fp);
    fclose(fp);
    CHECK_EQ_INT(fct_db_open(&db, path, FCT_DB_CREATE), FCT_ERR_DB);
    CHECK_STR_CONTAINS(fct_last_error(), "not a facetdb database or is corrupt");
    CHECK_EQ_INT(fct_db_open(&db, path, FCT_DB_READONLY), FCT_ERR_DB);

    /* An empty file is a database only for a caller that may create one
     * (index); any other leaves it as it was, without a schema. */
    tmp_db(path, sizeof path, "store_empty.db");
    fp = fopen(path, "wb");
    fclose(fp);
    for (int ro = 0; ro < 2; ro++) {
        CHECK_EQ_INT(fct_db_open(&db, path, ro ? FCT_DB_READONLY : 0), FCT_ERR_DB);
        CHECK_STR_CONTAINS(fct_last_error(), "is empty (not indexed yet)");
    }
    struct stat sb;
    CHECK(stat(path, &sb) == 0 && sb.st_size == 0);
    CHECK_EQ_INT(fct_db_open(&db, path, FCT_DB_CREATE), 0);
    fct_db_free(db);
    db = NULL;

    /* Another application's SQLite file. */
    tmp_db(path, sizeof path, "store_foreign.db");
    sqlite3 *h;
    sqlite3_open(path, &h);
    sqlite3_exec(h, "CREATE TABLE t(x)", NULL, NULL, NULL);
    sqlite3_close(h);
    CHECK_EQ_INT(fct_db_open(&db, path, FCT_DB_CREATE), FCT_ERR_DB);
    CHECK_STR_CONTAINS(fct_last_error(), "another application");

    /* A database from the future. */
    tmp_db(path, sizeof path, "store_future.db");
    CHECK_EQ_INT(fct_db_open(&db, path, FCT_DB_CREATE), 0);
    fct_db_free(db);
    db = NULL;
    sqlite3_open(path, &h);
    sqlite3_exec(h, "PRAGMA user_version = 99", NULL, NULL, NULL);
    sqlite3_close(h);
    CHECK_EQ_INT(fct_db_open(&db, path, 0), FCT_ERR_VERSION);
    CHECK_STR_CONTAINS(fct_last_error(), "schema version 99");
    CHECK_EQ_INT(fct_db_open(&db, path, FCT_DB_READONLY), FCT_ERR_VERSION);

    /* Versions no facetdb writes: negative (no migration may be looked up
     * for it), or ours without our tables (not a raw "no such table"). */
    static const struct {
        const char *name, *sql, *expect;
    } odd[] = {
        {"store_negver.db", "CREATE TABLE t(x); PRAGMA user_version = -1", "schema version -1"},
        {"store_minver.db", "PRAGMA user_version = -2147483648", "schema version -2147483648"},
        {"store_v1_empty.db", "PRAGMA user_version = 1", "lacks facetdb's tables"},
        {"store_v1_foreign.db", "CREATE TABLE x(a); PRAGMA user_version = 1",
         "lacks facetdb's tables"},
    };
    for (size_t i = 0; i < sizeof odd / sizeof odd[0]; i++) {
        tmp_db(path, sizeof path, odd[i].name);
        sqlite3_open(path, &h);
        CHECK_EQ_INT(sqlite3_exec(h, odd[i].sql, NULL, NULL, NULL), SQLITE_OK);
        sqlite3_close(h);
        for (int ro = 0; ro < 2; ro++) {
            CHECK_EQ_INT(fct_db_open(&db, path, ro ? FCT_DB_READONLY : FCT_DB_CREATE), FCT_ERR_DB);
            CHECK_MSG(strstr(fct_last_error(), odd[i].expect), "%s: %s", odd[i].name,
                      fct_last_error());
        }
        sqlite3_open(path, &h); /* left as it was: no schema written */
        sqlite3_stmt *q = NULL;
        sqlite3_prepare_v2(h, "SELECT count(*) FROM sqlite_master WHERE name = 'settings'", -1, &q,
                           NULL);
        CHECK(q && sqlite3_step(q) == SQLITE_ROW && sqlite3_column_int(q, 0) == 0);
        sqlite3_finalize(q);
        sqlite3_close(h);
    }

    /* A writer killed inside its first transaction (index killed while it
     * sets up a new database) leaves a hot rollback journal.  A read-only
     * open replays the journal (not "read-only") and sees the empty
     * database the writer started from. */
    tmp_db(path, sizeof path, "store_hot.db");
    pid_t pid = fork();
    if (pid == 0) {
        sqlite3_open(path, &h);
        sqlite3_exec(h, "PRAGMA cache_size = 1; BEGIN; CREATE TABLE t(x)", NULL, NULL, NULL);
        for (int i = 0; i < 3000; i++) /* spills pages to the file: the journal is hot */
            sqlite3_exec(h, "INSERT INTO t VALUES (printf('%0200d', 7))", NULL, NULL, NULL);
        _exit(0); /* no COMMIT, no close */
    }
    int status = 0;
    CHECK(pid > 0 && waitpid(pid, &status, 0) == pid && WIFEXITED(status));
    char journal[4300];
    snprintf(journal, sizeof journal, "%s-journal", path);
    CHECK_MSG(access(journal, F_OK) == 0, "no hot journal made");
    CHECK_EQ_INT(fct_db_open(&db, path, FCT_DB_READONLY), FCT_ERR_DB);
    CHECK_STR_CONTAINS(fct_last_error(), "is empty (not indexed yet)");
    fct_db_free(NULL);
}

/* A fake model with two levels and one vector of every kind. */
typedef struct fake {
    fct_db_entry e;
    fct_db_level lv[2];
    fct_sig_polygon poly[2][3];
    fct_db_vector vec[8];
    float data[8][512];
} fake;

static void fake_init(fake *f, const char *path, const char *label, uint64_t seed,
                      const fct_desc_params *p)
{
    memset(f, 0, sizeof *f);
    uint64_t s = seed;
    f->e.model.path = path;
    f->e.model.name = "m";
    f->e.model.label = label;
    f->e.model.hash = fct_rand_next(&s);
    f->e.model.size = 1234;
    f->e.model.n_vertices = 8;
    f->e.model.n_faces = 12;
    f->e.model.n_triangles = 12;
    f->e.model.area = 6;
    f->e.model.volume = NAN;
    f->e.model.bbox_hi[0] = f->e.model.bbox_hi[1] = f->e.model.bbox_hi[2] = 1;
    f->e.model.added = 1e9;
    for (int l = 0; l < 2; l++) {
        f->lv[l].report.eps = p->eps[l];
        f->lv[l].report.n_polygons = 3;
        f->lv[l].report.compression = 0.5 + l;
        f->lv[l].report.volume_in = NAN;
        f->lv[l].n_polygons = 3;
        f->lv[l].polygons = f->poly[l];
        for (int i = 0; i < 3; i++) {
            f->poly[l][i].rank = (uint32_t)i;
            f->poly[l][i].area = 3 - i;
            f->poly[l][i].n_vertices = 4 + (uint32_t)i;
            f->poly[l][i].normal[2] = 1;
            f->poly[l][i].elongation = 0.25 * i;
        }
    }
    f->e.n_levels = 2;
    f->e.levels = f->lv;
    uint32_t nk = 0;
    for (int k = 1; fct_desc_kind_name((fct_desc_kind)k) && nk < 8; k++, nk++) {
        uint32_t dim = fct_desc_dim((fct_desc_kind)k, p);
        if (dim > 512) dim = 512;
        for (uint32_t j = 0; j < dim; j++) f->data[nk][j] = (float)fct_rand_unit(&s);
        f->vec[nk] =
            (fct_db_vector){(fct_desc_kind)k, fct_desc_version((fct_desc_kind)k), dim, f->data[nk]};
    }
    f->e.n_vectors = nk;
    f->e.vectors = f->vec;
}

static int count_polys(void *ctx, int64_t id, double eps, const fct_sig_polygon *p)
{
    (void)id;
    (void)eps;
    int *n = ctx;
    if (p->rank == 0) CHECK_NEAR(p->area, 3, 0);
    (*n)++;
    return 0;
}

static void test_roundtrip(void)
{
    char path[4200];
    fct_db *db = NULL;
    fct_desc_params p;
    fct_desc_params_default(&p);
    tmp_db(path, sizeof path, "store_rt.db");
    CHECK_EQ_INT(fct_db_open(&db, path, FCT_DB_CREATE), 0);
    if (!db) return;
    CHECK_EQ_INT(fct_db_params_get(&p, db), FCT_ERR_NOTFOUND);
    fct_desc_params_default(&p);
    fct_desc_params rep = p;
    rep.eps[1] = rep.eps[0]; /* a repeat would store each polygonization twice */
    CHECK_EQ_INT(fct_db_params_check_set(db, &rep), FCT_ERR_INVALID);
    CHECK_STR_CONTAINS(fct_last_error(), "given twice");
    /* Parameters that would not read back are not stored: rule 5 and NaN
     * thresholds were, and left the database unsearchable. */
    fct_desc_params_default(&rep);
    rep.rule = 5;
    CHECK_EQ_INT(fct_db_params_check_set(db, &rep), FCT_ERR_INVALID);
    fct_desc_params_default(&rep);
    rep.eps[1] = rep.eps[2] = NAN;
    CHECK_EQ_INT(fct_db_params_check_set(db, &rep), FCT_ERR_INVALID);
    fct_desc_params got;
    CHECK_EQ_INT(fct_db_params_get(&got, db), FCT_ERR_NOTFOUND);
    CHECK_EQ_INT(fct_db_params_get(&rep, db), FCT_ERR_NOTFOUND);
    CHECK_EQ_INT(fct_db_params_check_set(db, &p), 0);
    CHECK_EQ_INT(fct_db_params_check_set(db, &p), 0);
    fct_desc_params q = p;
    q.eps[0] = 0.99;
    CHECK_EQ_INT(fct_db_params_check_set(db, &q), FCT_ERR_MISMATCH);
    CHECK_STR_CONTAINS(fct_last_error(), "other thresholds");

    static const char *const paths[] = {
        "/tmp/it's a \"quoted\" name.off", "/tmp/spaces  and\ttabs.ply", "/tmp/ünïcödé-形状.obj",
        "/tmp/new\nline.stl", "/tmp/semi;colon'); DROP TABLE models;--"};
    const size_t n = sizeof paths / sizeof paths[0];
    static fake f[5];
    int64_t ids[5], g0 = -1, g1 = -1;
    CHECK_EQ_INT(fct_db_generation(&g0, db), 0);
    CHECK_EQ_INT(fct_db_begin(db), 0);
    for (size_t i = 0; i < n; i++) {
        fake_init(&f[i], paths[i], i % 2 ? "b" : "a", i + 1, &p);
        CHECK_EQ_INT(fct_db_put(&ids[i], NULL, db, &f[i].e), 0);
    }
    CHECK_EQ_INT(fct_db_commit(db), 0);
    CHECK_EQ_INT(fct_db_generation(&g1, db), 0);
    CHECK_EQ_INT(g1, g0 + 1);

    fct_db_models *m = NULL;
    CHECK_EQ_INT(fct_db_models_new(&m, db, NULL), 0);
    CHECK_EQ_INT(m ? m->n : 0, n);
    for (size_t i = 0; m && i < n && i < m->n; i++) {
        CHECK(!strcmp(m->items[i].path, paths[i]));
        CHECK_EQ_INT(m->items[i].id, ids[i]);
        CHECK(m->items[i].hash == f[i].e.model.hash);
        CHECK(isnan(m->items[i].volume));
        CHECK_NEAR(m->items[i].bbox_hi[1], 1, 0);
    }
    fct_db_models_free(m);
    for (size_t i = 0; i < n; i++) {
        fct_db_filter flt = {0, paths[i], 0, 0};
        CHECK_EQ_INT(fct_db_models_new(&m, db, &flt), 0);
        CHECK_EQ_INT(m->n, 1);
        CHECK_EQ_INT(m->items[0].id, ids[i]);
        fct_db_models_free(m);
        fct_db_filter fh = {0, NULL, 1, f[i].e.model.hash};
        CHECK_EQ_INT(fct_db_models_new(&m, db, &fh), 0);
        CHECK_EQ_INT(m->n, 1);
        fct_db_models_free(m);
    }
    int np = 0;
    CHECK_EQ_INT(fct_db_polygons_foreach(db, ids[2], count_polys, &np), 0);
    CHECK_EQ_INT(np, 6);
    fct_poly_report r[4];
    CHECK_EQ_INT(fct_db_reports_get(r, 4, db, ids[1]), 2);
    CHECK_NEAR(r[1].compression, 1.5, 0);
    CHECK(isnan(r[0].volume_in));

    /* Vectors of the first kind come back bit for bit, with labels. */
    fct_db_vectors *v = NULL;
    CHECK_EQ_INT(fct_db_vectors_new(&v, db, f[0].vec[0].kind), 0);
    if (v) {
        CHECK_EQ_INT(v->n, n);
        CHECK_EQ_INT(v->n_labels, 2);
        CHECK(!strcmp(v->label_names[0], "a") && !strcmp(v->label_names[1], "b"));
        for (size_t i = 0; i < v->n; i++) {
            CHECK_EQ_INT(v->ids[i], ids[i]);
            CHECK_EQ_INT(v->labels[i], i % 2);
            CHECK(!memcmp(v->data + i * v->dim, f[i].data[0], v->dim * sizeof(float)));
        }
        CHECK_EQ_INT(v->generation, g1);
    }
    fct_db_vectors_free(v);

    /* Replace by path keeps the id and leaves one copy of every row. */
    fake_init(&f[0], paths[0], NULL, 99, &p);
    int64_t id2 = 0;
    int replaced = 0;
    CHECK_EQ_INT(fct_db_put(&id2, &replaced, db, &f[0].e), 0);
    CHECK_EQ_INT(id2, ids[0]);
    CHECK_EQ_INT(replaced, 1);
    np = 0;
    CHECK_EQ_INT(fct_db_polygons_foreach(db, 0, count_polys, &np), 0);
    CHECK_EQ_INT(np, 6 * (int)n);
    fct_db_info info;
    CHECK_EQ_INT(fct_db_info_get(&info, db), 0);
    CHECK_EQ_INT(info.n_models, n);
    CHECK_EQ_INT(info.n_labelled, n - 1);
    CHECK_EQ_INT(info.schema_version, FCT_DB_SCHEMA_VERSION);
    CHECK_EQ_INT(info.generation, g1 + 1);

    /* Move, label, remove. */
    CHECK_EQ_INT(fct_db_move(db, ids[1], "/elsewhere/x.off", "x"), 0);
    CHECK_EQ_INT(fct_db_set_label(db, ids[1], "z"), 0);
    fct_db_filter flt = {ids[1], NULL, 0, 0};
    CHECK_EQ_INT(fct_db_models_new(&m, db, &flt), 0);
    CHECK(m->n == 1 && !strcmp(m->items[0].path, "/elsewhere/x.off") &&
          !strcmp(m->items[0].label, "z"));
    fct_db_models_free(m);
    CHECK_EQ_INT(fct_db_generation(&g0, db), 0);
    CHECK_EQ_INT(g0, g1 + 1); /* moves and labels keep the descriptor set */
    CHECK_EQ_INT(fct_db_remove(db, ids[3]), 0);
    CHECK_EQ_INT(fct_db_remove(db, ids[3]), FCT_ERR_NOTFOUND);
    CHECK_EQ_INT(fct_db_move(db, 12345, "/x", "x"), FCT_ERR_NOTFOUND);
    CHECK_EQ_INT(fct_db_generation(&g0, db), 0);
    CHECK_EQ_INT(g0, g1 + 2);
    np = 0;
    CHECK_EQ_INT(fct_db_polygons_foreach(db, ids[3], count_polys, &np), 0);
    CHECK_EQ_INT(np, 0);

    /* A rolled-back batch leaves nothing. */
    CHECK_EQ_INT(fct_db_begin(db), 0);
    fake_init(&f[4], "/tmp/rolled-back.off", NULL, 7, &p);
    CHECK_EQ_INT(fct_db_put(NULL, &replaced, db, &f[4].e), 0);
    CHECK_EQ_INT(replaced, 0);
    CHECK_EQ_INT(fct_db_rollback(db), 0);
    fct_db_filter fr = {0, "/tmp/rolled-back.off", 0, 0};
    CHECK_EQ_INT(fct_db_models_new(&m, db, &fr), 0);
    CHECK_EQ_INT(m->n, 0);
    fct_db_models_free(m);

    /* Settings read back whole or not at all: a value cut to the buffer
     * would be read as another value. */
    char sb[8];
    int found = -1;
    CHECK_EQ_INT(fct_db_setting_set(db, "max_polygons", "1234567"), 0);
    CHECK_EQ_INT(fct_db_setting_get(sb, sizeof sb, &found, db, "max_polygons"), 0);
    CHECK(found == 1 && !strcmp(sb, "1234567"));
    CHECK_EQ_INT(fct_db_setting_set(db, "max_polygons", "12345678"), 0);
    CHECK_EQ_INT(fct_db_setting_get(sb, sizeof sb, &found, db, "max_polygons"), FCT_ERR_LIMIT);
    CHECK(sb[0] == '\0');
    CHECK_STR_CONTAINS(fct_last_error(), "'max_polygons' is 8 bytes long");
    CHECK_EQ_INT(fct_db_setting_get(sb, sizeof sb, &found, db, "no such key"), 0);
    CHECK(found == 0 && sb[0] == '\0');
    CHECK_EQ_INT(fct_db_setting_set(db, "max_polygons", "64"), 0);
    CHECK_EQ_INT(fct_db_setting_get(sb, sizeof sb, NULL, db, "max_polygons"), 0); /* found NULL */
    CHECK(!strcmp(sb, "64"));
    /* A NULL key or value is refused, not stored as a row (SQLite's
     * PRIMARY KEY takes NULL). */
    CHECK_EQ_INT(fct_db_setting_set(db, NULL, "v"), FCT_ERR_INVALID);
    CHECK_EQ_INT(fct_db_setting_set(db, "k", NULL), FCT_ERR_INVALID);
    CHECK_EQ_INT(fct_db_setting_get(sb, sizeof sb, &found, db, NULL), FCT_ERR_INVALID);
    fct_db_free(db);

    /* A damaged generation counter is named, not read as 0. */
    sqlite3 *h = NULL;
    CHECK_EQ_INT(sqlite3_open(path, &h), SQLITE_OK);
    CHECK_EQ_INT(sqlite3_exec(h, "UPDATE settings SET value = '12x' WHERE key = 'generation'", NULL,
                              NULL, NULL),
                 SQLITE_OK);
    CHECK_EQ_INT(sqlite3_changes(h), 1);
    sqlite3_close(h);
    CHECK_EQ_INT(fct_db_open(&db, path, FCT_DB_READONLY), 0);
    CHECK_EQ_INT(fct_db_generation(&g0, db), FCT_ERR_DB);
    CHECK_STR_CONTAINS(fct_last_error(), "'generation' is '12x', not an integer");
    fct_db_free(db);
    CHECK_EQ_INT(sqlite3_open(path, &h), SQLITE_OK);
    char sql[96];
    snprintf(sql, sizeof sql, "UPDATE settings SET value = '%lld' WHERE key = 'generation'",
             (long long)(g1 + 2));
    CHECK_EQ_INT(sqlite3_exec(h, sql, NULL, NULL, NULL), SQLITE_OK);
    sqlite3_close(h);

    /* Reopen read-only: everything is still there. */
    CHECK_EQ_INT(fct_db_open(&db, path, FCT_DB_READONLY), 0);
    CHECK_EQ_INT(fct_db_models_new(&m, db, NULL), 0);
    CHECK_EQ_INT(m ? m->n : 0, n - 1);
    fct_db_models_free(m);
    CHECK(fct_db_put(NULL, NULL, db, &f[4].e) != 0);
    fct_db_free(db);
}

/* ---- readers without write access ------------------------------------------- */

/* In a child as user nobody (who cannot write the folder, so reads the file
 * as immutable): open, count the models, tell the parent through `ready`,
 * hold the database `hold_ms`, close.  Exit status: 0, or 1 + what failed. */
static int nobody_reader(const char *path, int ready, int hold_ms, int64_t want)
{
    if (setgid(65534) != 0 || setuid(65534) != 0) return 10;
    fct_db *db = NULL;
    if (fct_db_open(&db, path, FCT_DB_READONLY)) {
        fprintf(stderr, "nobody: %s\n", fct_last_error());
        return 2;
    }
    fct_db_info info;
    int bad = fct_db_info_get(&info, db) != 0 || info.n_models != want;
    if (ready >= 0 && write(ready, "r", 1) != 1) bad = 1;
    struct timespec ts = {hold_ms / 1000, (hold_ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
    fct_db_free(db);
    return bad ? 3 : 0;
}

/* A reader that cannot write the file reads it without SQLite's locks; a
 * writer checkpointing under it made it report the database as corrupt.
 * The writer must now wait for that reader to end, and the reader sees
 * what was committed before it and, next time, after. */
static void test_reader_without_write_access(void)
{
    if (geteuid() != 0) {
        printf("skip   test_reader_without_write_access: needs root to run a child as nobody\n");
        return;
    }
    char dir[] = "/tmp/fct_ro_XXXXXX", path[64];
    CHECK(mkdtemp(dir) != NULL);
    CHECK_EQ_INT(chmod(dir, 0755), 0); /* nobody may read, not write */
    snprintf(path, sizeof path, "%s/ro.db", dir);
    fct_db *db = NULL;
    fct_desc_kind kind;
    CHECK_EQ_INT(fct_db_open(&db, path, FCT_DB_CREATE), 0);
    CHECK_EQ_INT(fill_random(db, 40, 3, &kind), 0);
    fct_db_free(db);

    int fds[2];
    CHECK_EQ_INT(pipe(fds), 0);
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0) {
        close(fds[0]);
        _exit(nobody_reader(path, fds[1], 600, 40));
    }
    close(fds[1]);
    char c = 0;
    CHECK_EQ_INT(read(fds[0], &c, 1), 1); /* the reader has the database open */
    close(fds[0]);
    double t0 = fct_time_now();
    CHECK_EQ_INT(fct_db_open(&db, path, 0), 0);
    double waited = fct_time_now() - t0;
    CHECK_MSG(waited > 0.3, "the writer waited %.3f s, not for the reader's 0.6 s", waited);
    CHECK_EQ_INT(fct_db_remove(db, 1), 0);
    fct_db_free(db);
    int status = -1;
    CHECK_EQ_INT(waitpid(pid, &status, 0), pid);
    CHECK_MSG(WIFEXITED(status) && WEXITSTATUS(status) == 0, "reader status %d", status);

    /* The next reader sees the removal. */
    fflush(NULL);
    pid = fork();
    if (pid == 0) _exit(nobody_reader(path, -1, 0, 39));
    CHECK_EQ_INT(waitpid(pid, &status, 0), pid);
    CHECK_MSG(WIFEXITED(status) && WEXITSTATUS(status) == 0, "second reader status %d", status);

    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    CHECK_EQ_INT(system(cmd), 0);
}

FCT_TESTS(TEST(test_open_errors), TEST(test_roundtrip), TEST(test_reader_without_write_access))
