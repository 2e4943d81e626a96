/* The nearest-neighbour index (db/db_index.c, db_index_file.c) with
 * synthetic vectors: recall of the forest, its file's fault detection, and
 * distinct answers from a small forest. */
#include "db_test_util.h"
#include "facet_db.h"
#include "fct_test.h"

#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static void test_index_recall(void)
{
    char path[4200];
    fct_db *db = NULL;
    fct_desc_kind kind;
    uint32_t n = getenv("FCT_SANITIZED") ? 2500 : 5000;
    tmp_db(path, sizeof path, "store_index.db");
    CHECK_EQ_INT(fct_db_open(&db, path, FCT_DB_CREATE), 0);
    if (!db) return;
    CHECK_EQ_INT(fill_random(db, n, 5, &kind), 0);
    fct_db_index *ix = NULL;
    char notice[512];
    CHECK_EQ_INT(fct_db_index_open(&ix, notice, sizeof notice, db, kind, NULL), 0);
    if (!ix) return;
    CHECK_EQ_INT(fct_db_index_method(ix), FCT_DB_METHOD_KDTREE);
    CHECK_STR_CONTAINS(notice, "is missing");
    const fct_db_vectors *v = fct_db_index_vectors(ix);
    CHECK_EQ_INT(v->n, n);
    /* Queries: stored vectors perturbed a little; recall@10 vs exact. */
    uint64_t s = 77;
    float *q = malloc(v->dim * sizeof *q);
    fct_db_hit a[10], b[10];
    int hits = 0, total = 0, top_ok = 0, nq = 200;
    for (int t = 0; t < nq; t++) {
        size_t r = (size_t)(fct_rand_next(&s) % v->n);
        for (uint32_t j = 0; j < v->dim; j++)
            q[j] = v->data[r * v->dim + j] + (float)(0.05 * (fct_rand_unit(&s) - 0.5));
        int na = fct_db_index_search(a, NULL, ix, q, 10, 1),
            nb = fct_db_index_search(b, NULL, ix, q, 10, 0);
        CHECK_EQ_INT(na, 10);
        CHECK_EQ_INT(nb, 10);
        for (int i = 0; i < na; i++)
            for (int j = 0; j < nb; j++)
                if (a[i].id == b[j].id) hits++;
        total += na;
        top_ok += a[0].id == b[0].id;
        for (int i = 1; i < na; i++) CHECK(a[i - 1].distance <= a[i].distance);
    }
    /* The bounded exact scan equals a plain brute force (same order). */
    for (int t = 0; t < 20; t++) {
        size_t r = (size_t)(fct_rand_next(&s) % v->n);
        for (uint32_t j = 0; j < v->dim; j++)
            q[j] = v->data[r * v->dim + j] + (float)(0.3 * (fct_rand_unit(&s) - 0.5));
        CHECK_EQ_INT(fct_db_index_search(a, NULL, ix, q, 10, 1), 10);
        float best[10];
        int64_t bid[10];
        int nb = 0;
        for (size_t i = 0; i < v->n; i++) {
            float d = 0;
            for (uint32_t j = 0; j < v->dim; j++) d += fabsf(q[j] - v->data[i * v->dim + j]);
            int at = nb < 10 ? nb++ : 10;
            while (at > 0 && d < best[at - 1]) {
                if (at < 10) best[at] = best[at - 1], bid[at] = bid[at - 1];
                at--;
            }
            if (at < 10) best[at] = d, bid[at] = v->ids[i];
        }
        for (int i = 0; i < 10; i++) {
            CHECK_EQ_INT(a[i].id, bid[i]);
            CHECK_NEAR(a[i].distance, best[i], 1e-3 * best[i]);
        }
    }
    double recall = (double)hits / total;
    printf("recall@10 (kd-forest vs exact, %u vectors of dim %u): %.3f, top-1 agreement %d/%d\n", n,
           v->dim, recall, top_ok, nq);
    CHECK(recall >= 0.95);
    /* Stored vector queried exactly: itself at distance 0. */
    CHECK_EQ_INT(fct_db_index_search(a, NULL, ix, v->data + 17 * v->dim, 3, 0), 3);
    CHECK(a[0].id == v->ids[17] && a[0].distance == 0);
    /* k > 250 falls back to the exact scan and stays ordered. */
    fct_db_hit *big = malloc(300 * sizeof *big);
    fct_db_method used = FCT_DB_METHOD_AUTO;
    CHECK_EQ_INT(fct_db_index_search(big, &used, ix, q, 300, 0), 300);
    CHECK_EQ_INT(used, FCT_DB_METHOD_EXACT); /* and says so */
    for (int i = 1; i < 300; i++) CHECK(big[i - 1].distance <= big[i].distance);
    CHECK_EQ_INT(fct_db_index_search(big, &used, ix, q, 10, 0), 10);
    CHECK_EQ_INT(used, FCT_DB_METHOD_KDTREE);
    CHECK_EQ_INT(fct_db_index_search(big, &used, ix, q, 10, 1), 10);
    CHECK_EQ_INT(used, FCT_DB_METHOD_EXACT);
    free(big);
    free(q);
    fct_db_index_free(ix);

    /* Reopened: the saved file is used as is. */
    CHECK_EQ_INT(fct_db_index_open(&ix, notice, sizeof notice, db, kind, NULL), 0);
    CHECK_MSG(notice[0] == '\0', "notice: %s", notice);
    fct_db_index_free(ix);

    char file[4400], copy[4500];
    fct_db_index_file(file, sizeof file, path, kind);
    snprintf(copy, sizeof copy, "%s.good", file);
    char cmd[9100];
    snprintf(cmd, sizeof cmd, "cp '%s' '%s'", file, copy);
    CHECK_EQ_INT(system(cmd), 0);
    FILE *fp = fopen(file, "rb");
    fseek(fp, 0, SEEK_END);
    long size = ftell(fp);
    fclose(fp);

    struct {
        const char *what, *expect;
    } faults[] = {{"truncate", "truncated"},
                  {"flip", "corrupt"},
                  {"delete", "missing"},
                  {"garbage", "trailer"},
                  {"payload-trunc", "trailer"}};
    for (size_t fi = 0; fi < sizeof faults / sizeof faults[0]; fi++) {
        snprintf(cmd, sizeof cmd, "cp '%s' '%s'", copy, file);
        CHECK_EQ_INT(system(cmd), 0);
        if (!strcmp(faults[fi].what, "truncate")) {
            CHECK_EQ_INT(truncate(file, size / 2), 0);
        } else if (!strcmp(faults[fi].what, "payload-trunc")) {
            CHECK_EQ_INT(truncate(file, size - 1), 0);
        } else if (!strcmp(faults[fi].what, "flip")) {
            fp = fopen(file, "r+b");
            fseek(fp, size / 3, SEEK_SET);
            int c = fgetc(fp);
            fseek(fp, size / 3, SEEK_SET);
            fputc(c ^ 0x10, fp);
            fclose(fp);
        } else if (!strcmp(faults[fi].what, "delete")) {
            CHECK_EQ_INT(unlink(file), 0);
        } else {
            fp = fopen(file, "wb");
            for (long i = 0; i < size; i++) fputc((int)((i * 131) & 0xff), fp);
            fclose(fp);
        }
        CHECK_EQ_INT(fct_db_index_open(&ix, notice, sizeof notice, db, kind, NULL), 0);
        CHECK_MSG(strstr(notice, faults[fi].expect) && strstr(notice, "rebuilt"), "%s: notice '%s'",
                  faults[fi].what, notice);
        fct_db_index_free(ix);
        /* The rebuilt file is good again. */
        CHECK_EQ_INT(fct_db_index_open(&ix, notice, sizeof notice, db, kind, NULL), 0);
        CHECK_MSG(notice[0] == '\0', "%s: after rebuild: %s", faults[fi].what, notice);
        fct_db_index_free(ix);
    }

    /* What info reports, without opening the index. */
    fct_db_file_state fs = FCT_DB_FILE_BAD;
    CHECK_EQ_INT(fct_db_index_file_state(&fs, notice, sizeof notice, db, kind), 0);
    CHECK_MSG(fs == FCT_DB_FILE_CURRENT && !notice[0], "state %d: %s", (int)fs, notice);

    /* Stale: the database changed after the file was written. */
    CHECK_EQ_INT(fct_db_remove(db, 5), 0);
    CHECK_EQ_INT(fct_db_index_file_state(&fs, notice, sizeof notice, db, kind), 0);
    CHECK_EQ_INT(fs, FCT_DB_FILE_STALE);
    CHECK_STR_CONTAINS(notice, "is stale");
    /* A stale file's payload is not read: a flipped byte in it leaves the
     * verdict stale (it is rebuilt either way). */
    {
        FILE *fp = fopen(file, "r+b");
        CHECK(fp != NULL);
        if (fp) {
            fseek(fp, 100, SEEK_SET);
            int ch = fgetc(fp);
            fseek(fp, 100, SEEK_SET);
            fputc(ch ^ 0x55, fp);
            fclose(fp);
        }
        CHECK_EQ_INT(fct_db_index_file_state(&fs, notice, sizeof notice, db, kind), 0);
        CHECK_EQ_INT(fs, FCT_DB_FILE_STALE);
    }
    CHECK_EQ_INT(fct_db_index_open(&ix, notice, sizeof notice, db, kind, NULL), 0);
    CHECK_STR_CONTAINS(notice, "stale");
    fct_db_index_free(ix);
    CHECK_EQ_INT(fct_db_index_file_state(&fs, NULL, 0, db, kind), 0);
    CHECK_EQ_INT(fs, FCT_DB_FILE_CURRENT);
    CHECK_EQ_INT(truncate(file, size / 2), 0);
    CHECK_EQ_INT(fct_db_index_file_state(&fs, notice, sizeof notice, db, kind), 0);
    CHECK_EQ_INT(fs, FCT_DB_FILE_BAD);
    CHECK_STR_CONTAINS(notice, "truncated");
    CHECK_EQ_INT(unlink(file), 0);
    CHECK_EQ_INT(fct_db_index_file_state(&fs, notice, sizeof notice, db, kind), 0);
    CHECK_EQ_INT(fs, FCT_DB_FILE_MISSING);
    fct_db_free(db);

    /* From another database: same vectors, other uid. */
    char other[4200], ofile[4400];
    tmp_db(other, sizeof other, "store_index_other.db");
    CHECK_EQ_INT(fct_db_open(&db, other, FCT_DB_CREATE), 0);
    CHECK_EQ_INT(fill_random(db, n, 5, &kind), 0);
    CHECK_EQ_INT(fct_db_index_open(&ix, notice, sizeof notice, db, kind, NULL), 0);
    fct_db_index_free(ix);
    fct_db_index_file(ofile, sizeof ofile, other, kind);
    snprintf(cmd, sizeof cmd, "cp '%s' '%s'", copy, ofile);
    CHECK_EQ_INT(system(cmd), 0);
    CHECK_EQ_INT(fct_db_index_open(&ix, notice, sizeof notice, db, kind, NULL), 0);
    CHECK_STR_CONTAINS(notice, "another database");
    fct_db_index_free(ix);
    fct_db_free(db);
    unlink(copy);
}

/* A kd-forest of few vectors: FLANN's search heap holds as many branches as
 * there are vectors, so with 8 trees it drops some and finds fewer than k;
 * the slots it did not fill must not be read as answers (garbage rows, the
 * same model twice, another missing).  Every answer must list distinct
 * models, min(k, n) of them. */
static void test_index_distinct(void)
{
    static const uint32_t sizes[] = {2, 3, 14, 40, 120};
    fct_db_index_opts o;
    fct_db_index_opts_default(&o);
    o.method = FCT_DB_METHOD_KDTREE;
    o.save = 0;
    for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; si++) {
        char path[4200], name[64];
        uint32_t n = sizes[si];
        snprintf(name, sizeof name, "store_distinct_%u.db", n);
        tmp_db(path, sizeof path, name);
        fct_db *db = NULL;
        fct_desc_kind kind;
        CHECK_EQ_INT(fct_db_open(&db, path, FCT_DB_CREATE), 0);
        if (!db) return;
        CHECK_EQ_INT(fill_random(db, n, 11 + n, &kind), 0);
        fct_db_index *ix = NULL;
        CHECK_EQ_INT(fct_db_index_open(&ix, NULL, 0, db, kind, &o), 0);
        if (!ix) {
            fct_db_free(db);
            return;
        }
        const fct_db_vectors *v = fct_db_index_vectors(ix);
        fct_db_hit *hits = malloc((n + 1) * sizeof *hits);
        int bad = 0;
        for (uint32_t r = 0; r < n; r++) {
            const uint32_t ks[] = {n + 1, n, n > 1 ? n - 1 : 1, n / 2 + 1};
            for (size_t ki = 0; ki < sizeof ks / sizeof ks[0]; ki++) {
                uint32_t k = ks[ki], want = k < n ? k : n;
                int got = fct_db_index_search(hits, NULL, ix, v->data + (size_t)r * v->dim, k, 0);
                int distinct = got == (int)want;
                for (int i = 0; distinct && i < got; i++)
                    for (int j = 0; j < i; j++)
                        if (hits[i].id == hits[j].id || hits[i].row >= n) distinct = 0;
                for (int i = 1; distinct && i < got; i++)
                    if (hits[i - 1].distance > hits[i].distance) distinct = 0;
                if (!distinct && bad++ < 3)
                    CHECK_MSG(distinct, "%u vectors, row %u, k %u: %d answers, not %u distinct", n,
                              r, k, got, want);
            }
        }
        CHECK_EQ_INT(bad, 0);
        free(hits);
        fct_db_index_free(ix);
        fct_db_free(db);
    }
}

FCT_TESTS(TEST(test_index_recall), TEST(test_index_distinct))
