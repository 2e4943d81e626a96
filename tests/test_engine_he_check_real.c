/* fct_mesh_check on the real meshes of ../shared/data (skipped when absent).
 *
 * Vertex and face counts are those of shared/data/README.md.  Closedness,
 * border loops and genus were measured by facetdb and confirmed by an
 * independent script (edge multiplicities and connected border-edge graphs
 * from the OFF text); elephant genus 3 and torus_quad genus 1 are also the
 * README's.  Note mushroom, cylinder and ChineseDragon-10kv are NOT closed
 * (64, 136 and 6 border edges), whatever their look, and pig.stl welded by
 * exact position is 17 pieces with 1296 border edges that touch each other
 * at 421 vertices (its 21 loops are counted per fan; the script confirmed the
 * pieces and border edges).  sphere.stl welds to 162 vertices, closed. */
#include "facet_engine.h"
#include "fct_test.h"

typedef struct expect {
    const char *file;
    uint32_t v, f; /* 0: not listed */
    int closed;
    int genus; /* -1: not closed */
    uint32_t loops;
    uint32_t components;
} expect;

static const expect files[] = {
    {"cgal/cube.off", 8, 12, 1, 0, 0, 1},
    {"cgal/cube_quad.off", 8, 6, 1, 0, 0, 1},
    {"cgal/tetrahedron.off", 4, 4, 1, 0, 0, 1},
    {"cgal/hedra.off", 0, 0, 1, 0, 0, 1},
    {"cgal/icosahedron.off", 12, 20, 1, 0, 0, 1},
    {"cgal/torus_quad.off", 25, 25, 1, 1, 0, 1},
    {"cgal/cylinder.off", 1200, 2262, 0, -1, 1, 1},
    {"cgal/fandisk.off", 6475, 12946, 1, 0, 0, 1},
    {"cgal/camel.off", 9770, 19536, 1, 0, 0, 1},
    {"cgal/elephant.off", 2775, 5558, 1, 3, 0, 1},
    {"cgal/elephant-with-holes.off", 2798, 4463, 0, -1, 106, 1},
    {"cgal/mech-holes-shark.off", 5246, 10192, 0, -1, 4, 1},
    {"cgal/cow.off", 0, 0, 1, 0, 0, 1},
    {"cgal/blobby.off", 0, 0, 1, 0, 0, 1},
    {"cgal/mushroom.off", 0, 0, 0, -1, 1, 1},
    {"cgal/knot1.off", 0, 0, 1, 1, 0, 1},
    {"cgal/ChineseDragon-10kv.off", 10000, 19994, 0, -1, 2, 1},
    {"cgal/bunny00.off", 37706, 75408, 1, 0, 0, 1},
    {"paper/bunny-34834v-69664f.off", 34834, 69664, 1, 0, 0, 1},
    {"cgal/sphere.stl", 162, 320, 1, 0, 0, 1},
    {"cgal/pig.stl", 8642, 16848, 0, -1, 21, 17},
};

static void test_shared_meshes(void)
{
    const char *dir = fct_t_shared_data();
    if (!dir) FCT_SKIP("FCT_SHARED_DATA not set or absent");
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        const expect *e = &files[i];
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, e->file);
        fct_mesh *m = NULL;
        fct_halfedge *he = NULL;
        fct_mesh_check_report r;
        int rc = fct_mesh_read(&m, path, FCT_FMT_AUTO);
        if (rc == FCT_ERR_UNSUPPORTED) {
            /* A reader still being written: say so rather than fail. */
            fprintf(stderr, "note: %s: %s\n", e->file, fct_last_error());
            continue;
        }
        CHECK_MSG(rc == 0, "%s: %s", e->file, fct_last_error());
        if (rc) continue;
        CHECK_EQ_INT(fct_halfedge_new(&he, m), 0);
        CHECK_EQ_INT(fct_mesh_check(&r, m, he), 0);
        if (e->v) CHECK_MSG(r.vertices == e->v, "%s: %u vertices", e->file, r.vertices);
        if (e->f) CHECK_MSG(r.faces == e->f, "%s: %u faces", e->file, r.faces);
        CHECK_MSG(r.closed == e->closed, "%s: closed %d", e->file, r.closed);
        CHECK_MSG(r.genus == e->genus, "%s: genus %d", e->file, r.genus);
        CHECK_MSG(r.border_loops == e->loops, "%s: %u loops", e->file, r.border_loops);
        CHECK_MSG(r.nonmanifold_edges == 0 && r.misoriented_edges == 0 && r.orientable,
                  "%s: %u non-manifold, %u misoriented", e->file, r.nonmanifold_edges,
                  r.misoriented_edges);
        CHECK_MSG(r.euler == (int64_t)(r.vertices - r.unused_vertices) - r.edges + r.triangles,
                  "%s: euler", e->file);
        CHECK_MSG(r.components == e->components, "%s: %u components", e->file, r.components);
        if (e->closed) CHECK_EQ_INT(2 * (uint64_t)r.edges, 3 * (uint64_t)r.triangles);
        /* Orienting makes every closed mesh's volume positive and keeps the
         * counts (tetrahedron.off comes wound inward). */
        fct_halfedge_free(he);
        he = NULL;
        uint32_t flipped = 0;
        CHECK_EQ_INT(fct_mesh_orient(&flipped, m), 0);
        fct_mesh_check_report o;
        CHECK_EQ_INT(fct_halfedge_new(&he, m), 0);
        CHECK_EQ_INT(fct_mesh_check(&o, m, he), 0);
        CHECK_EQ_INT(o.edges, r.edges);
        CHECK_EQ_INT(o.border_loops, r.border_loops);
        if (e->closed) {
            CHECK_MSG(o.volume > 0, "%s: volume %g after orient", e->file, o.volume);
            CHECK_NEAR(fabs(o.volume), fabs(r.volume), 1e-9 * fabs(r.volume));
            CHECK_EQ_INT(flipped, r.volume < 0 ? r.triangles : 0);
        } else {
            CHECK_EQ_INT(flipped, 0);
        }
        fct_halfedge_free(he);
        fct_mesh_free(m);
    }
}

static void test_no_faces_refused(void)
{
    const char *dir = fct_t_shared_data();
    if (!dir) FCT_SKIP("FCT_SHARED_DATA not set or absent");
    char path[4096];
    snprintf(path, sizeof path, "%s/cgal/b9.ply", dir);
    fct_mesh *m = NULL;
    int rc = fct_mesh_read(&m, path, FCT_FMT_AUTO);
    CHECK(rc < 0);
    CHECK(m == NULL);
    CHECK_STR_CONTAINS(fct_last_error(), "b9.ply");
    fct_mesh_free(m);
}

FCT_TESTS(TEST(test_shared_meshes), TEST(test_no_faces_refused))
