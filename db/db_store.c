/* Models and their rows: put (whole or nothing), move, label, remove, and the
 * read side used by list, info and signature. */
#include "db_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* SQLite stores NaN as NULL; read it back as NaN. */
static void bind_real(sqlite3_stmt *s, int i, double v)
{
    if (isnan(v)) sqlite3_bind_null(s, i);
    else sqlite3_bind_double(s, i, v);
}

static double column_real(sqlite3_stmt *s, int i)
{
    return sqlite3_column_type(s, i) == SQLITE_NULL ? NAN : sqlite3_column_double(s, i);
}

static void bind_model(sqlite3_stmt *s, const fct_db_model *m)
{
    sqlite3_bind_text(s, 1, m->path, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 2, m->name ? m->name : "", -1, SQLITE_STATIC);
    if (m->label) sqlite3_bind_text(s, 3, m->label, -1, SQLITE_STATIC);
    else sqlite3_bind_null(s, 3);
    sqlite3_bind_int64(s, 4, (sqlite3_int64)m->hash);
    sqlite3_bind_int64(s, 5, m->size);
    sqlite3_bind_int64(s, 6, m->n_vertices);
    sqlite3_bind_int64(s, 7, m->n_faces);
    sqlite3_bind_int64(s, 8, m->n_triangles);
    bind_real(s, 9, m->area);
    bind_real(s, 10, m->volume);
    for (int j = 0; j < 3; j++) {
        bind_real(s, 11 + j, m->bbox_lo[j]);
        bind_real(s, 14 + j, m->bbox_hi[j]);
    }
    sqlite3_bind_double(s, 17, m->added);
}

static int find_path(fct_db *db, const char *path, int64_t *id)
{
    sqlite3_stmt *s = NULL;
    int st = fcti_stmt(&s, db, FCTI_ST_MODEL_BY_PATH);
    if (st) return st;
    sqlite3_bind_text(s, 1, path, -1, SQLITE_STATIC);
    int rc = sqlite3_step(s);
    *id = rc == SQLITE_ROW ? sqlite3_column_int64(s, 0) : 0;
    sqlite3_reset(s);
    return rc == SQLITE_ROW || rc == SQLITE_DONE ? 0 : fcti_sql_fail(db, rc, "looking up a path");
}

static int delete_children(fct_db *db, int64_t id)
{
    static const fcti_stmt_id del[] = {FCTI_ST_LEVEL_DELETE, FCTI_ST_POLY_DELETE,
                                       FCTI_ST_DESC_DELETE};
    for (size_t i = 0; i < sizeof del / sizeof del[0]; i++) {
        sqlite3_stmt *s = NULL;
        int st = fcti_stmt(&s, db, del[i]);
        if (st) return st;
        sqlite3_bind_int64(s, 1, id);
        if ((st = fcti_step_done(db, s, "deleting a model's rows"))) return st;
        sqlite3_reset(s);
    }
    return 0;
}

static int put_levels(fct_db *db, int64_t id, const fct_db_entry *e)
{
    sqlite3_stmt *s = NULL;
    int st;
    for (uint32_t l = 0; l < e->n_levels; l++) {
        const fct_poly_report *r = &e->levels[l].report;
        if ((st = fcti_stmt(&s, db, FCTI_ST_LEVEL_INSERT))) return st;
        sqlite3_bind_int64(s, 1, id);
        sqlite3_bind_int(s, 2, (int)l);
        sqlite3_bind_double(s, 3, r->eps);
        sqlite3_bind_int64(s, 4, r->v_in);
        sqlite3_bind_int64(s, 5, r->f_in);
        sqlite3_bind_int64(s, 6, r->v_out);
        sqlite3_bind_int64(s, 7, r->n_polygons);
        sqlite3_bind_int64(s, 8, r->polygon_space);
        sqlite3_bind_int64(s, 9, r->n_loops);
        sqlite3_bind_int64(s, 10, r->n_holes);
        bind_real(s, 11, r->area_in);
        bind_real(s, 12, r->area_out);
        bind_real(s, 13, r->dA_pct);
        bind_real(s, 14, r->volume_in);
        bind_real(s, 15, r->volume_out);
        bind_real(s, 16, r->dV_pct);
        bind_real(s, 17, r->compression);
        if ((st = fcti_step_done(db, s, "writing a polygonization"))) return st;
        for (uint32_t i = 0; i < e->levels[l].n_polygons; i++) {
            const fct_sig_polygon *p = &e->levels[l].polygons[i];
            if ((st = fcti_stmt(&s, db, FCTI_ST_POLY_INSERT))) return st;
            sqlite3_bind_int64(s, 1, id);
            sqlite3_bind_int(s, 2, (int)l);
            sqlite3_bind_int64(s, 3, i);
            bind_real(s, 4, p->area);
            bind_real(s, 5, p->area_share);
            bind_real(s, 6, p->perimeter);
            sqlite3_bind_int64(s, 7, p->n_vertices);
            sqlite3_bind_int64(s, 8, p->n_holes);
            sqlite3_bind_int64(s, 9, p->n_triangles);
            bind_real(s, 10, p->compactness);
            bind_real(s, 11, p->elongation);
            for (int j = 0; j < 3; j++) {
                bind_real(s, 12 + j, p->normal[j]);
                bind_real(s, 15 + j, p->centroid[j]);
            }
            if ((st = fcti_step_done(db, s, "writing a polygon"))) return st;
        }
    }
    return 0;
}

static int put_vectors(fct_db *db, int64_t id, const fct_db_entry *e)
{
    for (uint32_t i = 0; i < e->n_vectors; i++) {
        const fct_db_vector *v = &e->vectors[i];
        const char *kind = fct_desc_kind_name(v->kind);
        if (!kind) return fct_error_set(FCT_ERR_INVALID, "unknown descriptor kind %d", v->kind);
        sqlite3_stmt *s = NULL;
        int st = fcti_stmt(&s, db, FCTI_ST_DESC_INSERT);
        if (st) return st;
        sqlite3_bind_int64(s, 1, id);
        sqlite3_bind_text(s, 2, kind, -1, SQLITE_STATIC);
        sqlite3_bind_int64(s, 3, v->version);
        sqlite3_bind_int64(s, 4, v->dim);
        /* Host floats, which is little-endian IEEE 754 on every machine we build for. */
        sqlite3_bind_blob(s, 5, v->data, (int)(v->dim * sizeof(float)), SQLITE_STATIC);
        if ((st = fcti_step_done(db, s, "writing a descriptor"))) return st;
    }
    return 0;
}

int fct_db_put(int64_t *id_out, int *replaced, fct_db *db, const fct_db_entry *e)
{
    if (replaced) *replaced = 0;
    if (!e || !e->model.path) return fct_error_set(FCT_ERR_INVALID, "model without a path");
    int own, st, found = 0;
    int64_t id = 0;
    if ((st = fcti_autotx_begin(db, &own))) return st;
    /* A savepoint makes the model atomic even inside a larger batch. */
    if ((st = fcti_exec(db, "SAVEPOINT put_model", "starting a model"))) goto done;
    sqlite3_stmt *s = NULL;
    if ((st = find_path(db, e->model.path, &id))) goto undo;
    found = id != 0;
    if (id) {
        if ((st = delete_children(db, id))) goto undo;
        if ((st = fcti_stmt(&s, db, FCTI_ST_MODEL_UPDATE))) goto undo;
        bind_model(s, &e->model);
        sqlite3_bind_int64(s, 18, id);
        if ((st = fcti_step_done(db, s, "updating a model"))) goto undo;
    } else {
        if ((st = fcti_stmt(&s, db, FCTI_ST_MODEL_INSERT))) goto undo;
        bind_model(s, &e->model);
        if ((st = fcti_step_done(db, s, "adding a model"))) goto undo;
        id = sqlite3_last_insert_rowid(db->h);
    }
    if ((st = put_levels(db, id, e))) goto undo;
    if ((st = put_vectors(db, id, e))) goto undo;
    st = fcti_exec(db, "RELEASE put_model", "finishing a model");
    db->dirty = 1;
    goto done;
undo:
    sqlite3_exec(db->h, "ROLLBACK TO put_model; RELEASE put_model", NULL, NULL, NULL);
done:
    st = fcti_autotx_end(db, own, st);
    if (!st && id_out) *id_out = id;
    if (!st && replaced) *replaced = found;
    return st;
}

static int update_one(fct_db *db, fcti_stmt_id sid, int64_t id, const char *a, const char *b,
                      const char *what, int dirty)
{
    int own, st;
    if ((st = fcti_autotx_begin(db, &own))) return st;
    sqlite3_stmt *s = NULL;
    if ((st = fcti_stmt(&s, db, sid))) goto done;
    int i = 1;
    if (sid != FCTI_ST_MODEL_DELETE) {
        if (a) sqlite3_bind_text(s, i, a, -1, SQLITE_STATIC);
        else sqlite3_bind_null(s, i);
        i++;
    }
    if (sid == FCTI_ST_MODEL_MOVE) sqlite3_bind_text(s, i++, b ? b : "", -1, SQLITE_STATIC);
    sqlite3_bind_int64(s, i, id);
    if ((st = fcti_step_done(db, s, what))) goto done;
    if (sqlite3_changes(db->h) == 0) {
        st = fct_error_set(FCT_ERR_NOTFOUND, "database '%s' has no model %lld", db->path,
                           (long long)id);
        goto done;
    }
    if (dirty) db->dirty = 1;
done:
    return fcti_autotx_end(db, own, st);
}

int fct_db_move(fct_db *db, int64_t id, const char *path, const char *name)
{
    if (!path) return fct_error_set(FCT_ERR_INVALID, "no path");
    return update_one(db, FCTI_ST_MODEL_MOVE, id, path, name, "moving a model", 0);
}

int fct_db_set_label(fct_db *db, int64_t id, const char *label)
{
    return update_one(db, FCTI_ST_MODEL_LABEL, id, label, NULL, "labelling a model", 0);
}

int fct_db_remove(fct_db *db, int64_t id)
{
    int own, st;
    if ((st = fcti_autotx_begin(db, &own))) return st;
    if ((st = delete_children(db, id))) goto done;
    st = update_one(db, FCTI_ST_MODEL_DELETE, id, NULL, NULL, "removing a model", 1);
done:
    return fcti_autotx_end(db, own, st);
}

/* ---- reading ----------------------------------------------------------- */

void fct_db_models_free(fct_db_models *m)
{
    if (!m) return;
    for (size_t i = 0; i < m->n; i++) {
        free((char *)m->items[i].path);
        free((char *)m->items[i].name);
        free((char *)m->items[i].label);
    }
    free(m->items);
    free(m);
}

static char *dup_column(sqlite3_stmt *s, int i)
{
    const unsigned char *t = sqlite3_column_text(s, i);
    return t ? strdup((const char *)t) : NULL;
}

int fct_db_models_new(fct_db_models **out, fct_db *db, const fct_db_filter *f)
{
    *out = NULL;
    static const char sql[] =
        "SELECT id, path, name, label, hash, size, n_vertices, n_faces, n_triangles, area, "
        "volume, lo_x, lo_y, lo_z, hi_x, hi_y, hi_z, added FROM models "
        "WHERE (?1 = 0 OR id = ?1) AND (?2 IS NULL OR path = ?2) AND (?3 = 0 OR hash = ?4) "
        "ORDER BY id";
    sqlite3_stmt *s = NULL;
    fct_db_models *m = calloc(1, sizeof *m);
    size_t cap = 0;
    int st = 0;
    if (!m) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    int rc = sqlite3_prepare_v2(db->h, sql, -1, &s, NULL);
    if (rc != SQLITE_OK) {
        st = fcti_sql_fail(db, rc, "listing models");
        goto done;
    }
    sqlite3_bind_int64(s, 1, f ? f->id : 0);
    if (f && f->path) sqlite3_bind_text(s, 2, f->path, -1, SQLITE_STATIC);
    else sqlite3_bind_null(s, 2);
    sqlite3_bind_int(s, 3, f && f->by_hash);
    sqlite3_bind_int64(s, 4, f ? (sqlite3_int64)f->hash : 0);
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        if (m->n == cap) {
            size_t nc = cap ? 2 * cap : 64;
            fct_db_model *ni = realloc(m->items, nc * sizeof *ni);
            if (!ni) {
                st = fct_error_set(FCT_ERR_NOMEM, "out of memory");
                goto done;
            }
            m->items = ni;
            cap = nc;
        }
        fct_db_model *x = &m->items[m->n];
        memset(x, 0, sizeof *x);
        x->id = sqlite3_column_int64(s, 0);
        x->path = dup_column(s, 1);
        x->name = dup_column(s, 2);
        x->label = dup_column(s, 3);
        m->n++;
        if (!x->path || !x->name) {
            st = fct_error_set(FCT_ERR_NOMEM, "out of memory");
            goto done;
        }
        x->hash = (uint64_t)sqlite3_column_int64(s, 4);
        x->size = sqlite3_column_int64(s, 5);
        x->n_vertices = (uint32_t)sqlite3_column_int64(s, 6);
        x->n_faces = (uint32_t)sqlite3_column_int64(s, 7);
        x->n_triangles = (uint32_t)sqlite3_column_int64(s, 8);
        x->area = column_real(s, 9);
        x->volume = column_real(s, 10);
        for (int j = 0; j < 3; j++) {
            x->bbox_lo[j] = column_real(s, 11 + j);
            x->bbox_hi[j] = column_real(s, 14 + j);
        }
        x->added = column_real(s, 17);
    }
    if (rc != SQLITE_DONE) st = fcti_sql_fail(db, rc, "listing models");
done:
    sqlite3_finalize(s);
    if (st) {
        fct_db_models_free(m);
        return st;
    }
    *out = m;
    return 0;
}

int fct_db_polygons_foreach(fct_db *db, int64_t model_id, fct_db_polygon_fn fn, void *ctx)
{
    static const char sql[] =
        "SELECT p.model_id, z.eps, p.rank, p.area, p.area_share, p.perimeter, p.n_vertices, "
        "p.n_holes, p.n_triangles, p.compactness, p.elongation, p.nx, p.ny, p.nz, p.cx, p.cy, "
        "p.cz FROM polygons p JOIN polygonizations z ON z.model_id = p.model_id AND "
        "z.level = p.level WHERE (?1 = 0 OR p.model_id = ?1) "
        "ORDER BY p.model_id, p.level, p.rank";
    sqlite3_stmt *s = NULL;
    int rc = sqlite3_prepare_v2(db->h, sql, -1, &s, NULL), st = 0;
    if (rc != SQLITE_OK) return fcti_sql_fail(db, rc, "reading polygons");
    sqlite3_bind_int64(s, 1, model_id);
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        fct_sig_polygon p;
        memset(&p, 0, sizeof p);
        p.rank = (uint32_t)sqlite3_column_int64(s, 2);
        p.region = FCT_NONE;
        p.area = column_real(s, 3);
        p.area_share = column_real(s, 4);
        p.perimeter = column_real(s, 5);
        p.n_vertices = (uint32_t)sqlite3_column_int64(s, 6);
        p.n_holes = (uint32_t)sqlite3_column_int64(s, 7);
        p.n_triangles = (uint32_t)sqlite3_column_int64(s, 8);
        p.compactness = column_real(s, 9);
        p.elongation = column_real(s, 10);
        for (int j = 0; j < 3; j++) {
            p.normal[j] = column_real(s, 11 + j);
            p.centroid[j] = column_real(s, 14 + j);
        }
        if ((st = fn(ctx, sqlite3_column_int64(s, 0), sqlite3_column_double(s, 1), &p))) break;
    }
    if (!st && rc != SQLITE_DONE) st = fcti_sql_fail(db, rc, "reading polygons");
    sqlite3_finalize(s);
    return st;
}

int fct_db_reports_get(fct_poly_report *out, uint32_t cap, fct_db *db, int64_t model_id)
{
    static const char sql[] =
        "SELECT eps, v_in, f_in, v_out, n_polygons, polygon_space, n_loops, n_holes, area_in, "
        "area_out, dA_pct, volume_in, volume_out, dV_pct, compression FROM polygonizations "
        "WHERE model_id = ?1 ORDER BY level";
    sqlite3_stmt *s = NULL;
    int rc = sqlite3_prepare_v2(db->h, sql, -1, &s, NULL), n = 0;
    if (rc != SQLITE_OK) return fcti_sql_fail(db, rc, "reading polygonizations");
    sqlite3_bind_int64(s, 1, model_id);
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        if ((uint32_t)n < cap) {
            fct_poly_report *r = &out[n];
            memset(r, 0, sizeof *r);
            r->eps = column_real(s, 0);
            r->v_in = (uint32_t)sqlite3_column_int64(s, 1);
            r->f_in = (uint32_t)sqlite3_column_int64(s, 2);
            r->v_out = (uint32_t)sqlite3_column_int64(s, 3);
            r->n_polygons = (uint32_t)sqlite3_column_int64(s, 4);
            r->polygon_space = (uint32_t)sqlite3_column_int64(s, 5);
            r->n_loops = (uint32_t)sqlite3_column_int64(s, 6);
            r->n_holes = (uint32_t)sqlite3_column_int64(s, 7);
            r->area_in = column_real(s, 8);
            r->area_out = column_real(s, 9);
            r->dA_pct = column_real(s, 10);
            r->volume_in = column_real(s, 11);
            r->volume_out = column_real(s, 12);
            r->dV_pct = column_real(s, 13);
            r->compression = column_real(s, 14);
        }
        n++;
    }
    int st = rc == SQLITE_DONE ? n : fcti_sql_fail(db, rc, "reading polygonizations");
    sqlite3_finalize(s);
    return st;
}

int fct_db_info_get(fct_db_info *o, fct_db *db)
{
    memset(o, 0, sizeof *o);
    int st, found = 0;
    int64_t v = 0;
    if ((st = fcti_scalar(&v, db, "PRAGMA user_version", "summarising"))) return st;
    o->schema_version = (int)v;
    if ((st = fct_db_generation(&o->generation, db))) return st;
    const struct {
        const char *sql;
        int64_t *out;
    } counts[] = {{"SELECT count(*) FROM models", &o->n_models},
                  {"SELECT count(label) FROM models", &o->n_labelled},
                  {"SELECT count(DISTINCT label) FROM models", &o->n_classes},
                  {"SELECT count(*) FROM polygons", &o->n_polygons},
                  {"SELECT count(*) FROM descriptors", &o->n_vectors}};
    for (size_t i = 0; i < sizeof counts / sizeof counts[0]; i++)
        if ((st = fcti_scalar(counts[i].out, db, counts[i].sql, "summarising"))) return st;
    if ((st = fcti_setting_get(o->params_text, sizeof o->params_text, &found, db, "params")))
        return st;
    if (found && !fct_desc_params_parse(&o->params, o->params_text)) o->has_params = 1;
    struct stat sb;
    char wal[4200];
    if (stat(db->path, &sb) == 0) o->file_bytes = sb.st_size;
    snprintf(wal, sizeof wal, "%s-wal", db->path);
    if (stat(wal, &sb) == 0) o->file_bytes += sb.st_size;
    return 0;
}

int fct_db_check(fct_db *db)
{
    sqlite3_stmt *s = NULL;
    int rc = sqlite3_prepare_v2(db->h, "PRAGMA integrity_check", -1, &s, NULL), st = 0;
    if (rc == SQLITE_OK) rc = sqlite3_step(s);
    if (rc == SQLITE_ROW) {
        const char *t = (const char *)sqlite3_column_text(s, 0);
        if (!t || strcmp(t, "ok"))
            st = fct_error_set(FCT_ERR_DB, "database '%s' failed its integrity check: %s", db->path,
                               t ? t : "?");
    } else {
        st = fcti_sql_fail(db, rc, "checking integrity");
    }
    sqlite3_finalize(s);
    return st;
}
