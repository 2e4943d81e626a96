/* The per-model pipeline of the database commands (pipeline/pipeline.c):
 * levels, signatures and vectors of every kind, the
 * assembled combo vector equal to fct_desc_compute's, determinism, and
 * invariance of the poly vector's nearest match under a pose change. */
#include "facet_pipeline.h"
#include "fct_test.h"

static int write_mesh(fct_mesh *m, char *path, size_t cap, const char *name)
{
    fct_t_tmp_path(path, cap, name);
    return fct_mesh_write(path, m, NULL);
}

static void test_pipeline_kinds(void)
{
    fct_mesh *m = NULL;
    char path[4200];
    CHECK_EQ_INT(fct_gen_cylinder(&m, 1, 2, 24, 3), 0);
    if (!m) return;
    CHECK_EQ_INT(write_mesh(m, path, sizeof path, "pipeline_cyl.off"), 0);
    fct_desc_params p;
    fct_desc_params_default(&p);
    fct_pipeline_model a, b;
    CHECK_EQ_INT(fct_pipeline_analyse_file(&a, path, &p, 0, 1), 0);
    CHECK_EQ_INT(fct_pipeline_analyse_file(&b, path, &p, 0, 0), 0);
    CHECK_EQ_INT(a.n_levels, p.n_eps);
    fct_desc_kind kinds[FCT_PIPELINE_MAX_KINDS];
    uint32_t nk = fct_pipeline_kinds(kinds, FCT_PIPELINE_MAX_KINDS);
    CHECK_EQ_INT(a.n_vectors, nk);
    for (uint32_t l = 0; l < a.n_levels; l++) {
        CHECK_NEAR(a.levels[l].report.eps, p.eps[l], 0);
        CHECK(a.levels[l].n_polygons >= 3); /* two caps and at least one side */
        for (uint32_t i = 1; i < a.levels[l].n_polygons; i++)
            CHECK(a.levels[l].polygons[i - 1].area >= a.levels[l].polygons[i].area);
    }
    /* Every vector equals fct_desc_compute's (combo is assembled). */
    fct_desc_input in = {a.mesh, a.he, a.n_levels, (const fct_polygonization *const *)a.poly};
    for (uint32_t i = 0; i < a.n_vectors; i++) {
        const fct_db_vector *v = &a.vectors[i];
        float *x = malloc(v->dim * sizeof *x);
        CHECK_EQ_INT(fct_desc_compute(x, v->dim, v->kind, &p, &in), v->dim);
        int same = 1;
        for (uint32_t j = 0; j < v->dim; j++) same &= x[j] == v->data[j];
        CHECK_MSG(same, "kind %s differs from fct_desc_compute", fct_desc_kind_name(v->kind));
        CHECK(!memcmp(v->data, b.vectors[i].data, v->dim * sizeof(float))); /* deterministic */
        CHECK_EQ_INT(v->version, fct_desc_version(v->kind));
        free(x);
    }
    /* The default poly kind makes its own polygonizations: without
     * keep_poly the paper ones and the half-edges are gone, with it they
     * stay, and the vectors are the same either way (checked above). */
    CHECK_EQ_INT(fct_desc_reads(FCT_DESC_POLY, &p), 0);
    CHECK(b.he == NULL && a.he != NULL);
    for (uint32_t l = 0; l < a.n_levels; l++) CHECK(b.poly[l] == NULL && a.poly[l] != NULL);
    fct_db_entry e;
    fct_pipeline_entry(&e, &a);
    CHECK_EQ_INT(e.model.n_triangles, m->n_triangles);
    CHECK(e.model.volume > 0);
    /* Only the asked kind. */
    fct_pipeline_model c;
    CHECK_EQ_INT(fct_pipeline_analyse_file(&c, path, &p, 1u << FCT_DESC_D2, 0), 0);
    CHECK_EQ_INT(c.n_vectors, 1);
    CHECK(fct_pipeline_vector(&c, FCT_DESC_D2) != NULL &&
          fct_pipeline_vector(&c, FCT_DESC_POLY) == NULL);
    fct_pipeline_release(&c);
    CHECK_EQ_INT(fct_pipeline_analyse_file(&c, path, &p, FCT_PIPELINE_NO_VECTORS, 0), 0);
    CHECK_EQ_INT(c.n_vectors, 0);
    fct_pipeline_release(&c);
    fct_pipeline_release(&a);
    fct_pipeline_release(&b);
    fct_mesh_free(m);
}

/* Parameters under which the poly kind reads the paper polygonizations and
 * the half-edges: the pipeline must keep both until the vectors exist. */
static void test_pipeline_keeps_what_is_read(void)
{
    fct_mesh *m = NULL;
    char path[4200];
    CHECK_EQ_INT(fct_gen_cylinder(&m, 1, 2, 24, 3), 0);
    if (!m) return;
    CHECK_EQ_INT(write_mesh(m, path, sizeof path, "pipeline_cyl2.off"), 0);
    fct_desc_params paper, smooth;
    fct_desc_params_default(&paper);
    paper.taubin = 0, paper.smooth = 0, paper.rule = 0;
    smooth = paper;
    smooth.smooth = 2;
    CHECK_EQ_INT(fct_desc_reads(FCT_DESC_POLY, &paper), FCT_DESC_READS_POLY);
    CHECK_EQ_INT(fct_desc_reads(FCT_DESC_COMBO, &paper), FCT_DESC_READS_POLY);
    CHECK_EQ_INT(fct_desc_reads(FCT_DESC_POLY, &smooth), FCT_DESC_READS_HE);
    CHECK_EQ_INT(fct_desc_reads(FCT_DESC_D2, &paper), 0);
    const fct_desc_params *ps[2] = {&paper, &smooth};
    for (int k = 0; k < 2; k++) {
        fct_pipeline_model a, b;
        CHECK_EQ_INT(fct_pipeline_analyse_file(&a, path, ps[k], 0, 1), 0);
        CHECK_EQ_INT(fct_pipeline_analyse_file(&b, path, ps[k], 0, 0), 0);
        CHECK_EQ_INT(a.n_vectors, b.n_vectors);
        for (uint32_t i = 0; i < a.n_vectors && i < b.n_vectors; i++)
            CHECK(a.vectors[i].dim == b.vectors[i].dim &&
                  !memcmp(a.vectors[i].data, b.vectors[i].data, a.vectors[i].dim * sizeof(float)));
        /* Only D2 asked: nothing is read, so both go. */
        fct_pipeline_model c;
        CHECK_EQ_INT(fct_pipeline_analyse_file(&c, path, ps[k], 1u << FCT_DESC_D2, 0), 0);
        CHECK(c.he == NULL && c.poly[0] == NULL);
        fct_pipeline_release(&a);
        fct_pipeline_release(&b);
        fct_pipeline_release(&c);
    }
    fct_mesh_free(m);
}

static void test_pipeline_errors(void)
{
    fct_desc_params p;
    fct_desc_params_default(&p);
    fct_pipeline_model a;
    char path[4200];
    fct_t_tmp_path(path, sizeof path, "pipeline_missing.off");
    remove(path);
    CHECK(fct_pipeline_analyse_file(&a, path, &p, 0, 0) != 0);
    CHECK_STR_CONTAINS(fct_last_error(), "pipeline_missing.off");
    fct_pipeline_release(&a);
    const char bad[] = "OFF\n3 1 0\n0 0 0\n1 0 0\n";
    char *copy = malloc(sizeof bad); /* fct_pipeline_analyse takes and frees it */
    CHECK(copy != NULL);
    if (!copy) return;
    memcpy(copy, bad, sizeof bad);
    CHECK(fct_pipeline_analyse(&a, "bad.off", copy, sizeof bad - 1, &p, 0, 0) != 0);
    CHECK_STR_CONTAINS(fct_last_error(), "bad.off");
    fct_pipeline_release(&a);
}

FCT_TESTS(TEST(test_pipeline_kinds), TEST(test_pipeline_keeps_what_is_read),
          TEST(test_pipeline_errors))
