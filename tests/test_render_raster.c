/* The rasterizer draws a cube with the shading, colours, lines and framing
 * that facet_render.h documents, deterministically. */
#include "facet_render.h"
#include "fct_test.h"

/* Expected flat shade of a face of unit normal n (world), for a view basis
 * r, u, f and the default camera-space light, as facet_render.h states. */
static double expected_shade(const double n[3], const double r[3], const double u[3],
                             const double f[3], const double light[3], double ambient)
{
    double ll = sqrt(light[0] * light[0] + light[1] * light[1] + light[2] * light[2]);
    double cam[3] = {n[0] * r[0] + n[1] * r[1] + n[2] * r[2],
                     n[0] * u[0] + n[1] * u[1] + n[2] * u[2],
                     n[0] * f[0] + n[1] * f[1] + n[2] * f[2]};
    if (cam[2] < 0) cam[0] = -cam[0], cam[1] = -cam[1], cam[2] = -cam[2];
    double d = (cam[0] * light[0] + cam[1] * light[1] + cam[2] * light[2]) / ll;
    return ambient + (1 - ambient) * (d > 0 ? d : 0);
}

/* The iso view's basis as facet_render.h states it. */
static void iso_basis(double r[3], double u[3], double f[3])
{
    double s3 = sqrt(3), s2 = sqrt(2), s6 = sqrt(6);
    r[0] = 1 / s2, r[1] = 0, r[2] = -1 / s2;
    u[0] = -1 / s6, u[1] = 2 / s6, u[2] = -1 / s6;
    f[0] = f[1] = f[2] = 1 / s3;
}

static int px_eq(const fct_image *img, uint32_t x, uint32_t y, const uint8_t c[3], int tol)
{
    const uint8_t *p = fct_image_px(img, x, y);
    for (int k = 0; k < 3; k++)
        if (abs((int)p[k] - (int)c[k]) > tol) {
            fprintf(stderr, "  pixel (%u,%u) = (%d,%d,%d), want (%d,%d,%d)\n", x, y, p[0], p[1],
                    p[2], c[0], c[1], c[2]);
            return 0;
        }
    return 1;
}

static void shade_rgb(const uint8_t base[3], double s, uint8_t out[3])
{
    for (int k = 0; k < 3; k++) out[k] = (uint8_t)(base[k] * s + 0.5);
}

static void test_cube_front(void)
{
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_gen_box(&m, 2, 2, 2, 3), 0);
    fct_render_opts o;
    fct_render_opts_default(&o);
    o.view = FCT_RENDER_VIEW_FRONT;
    o.supersample = 1;
    o.margin = 0.1;
    fct_image *img = NULL;
    CHECK_EQ_INT(fct_image_new(&img, 200, 160, NULL), 0);
    CHECK_EQ_INT(fct_render_mesh(img, m, &o), 0);
    /* Front face: normal +z toward the viewer. */
    static const double r[3] = {1, 0, 0}, u[3] = {0, 1, 0}, f[3] = {0, 0, 1};
    uint8_t want[3];
    shade_rgb(o.base_color, expected_shade(f, r, u, f, o.light, o.ambient), want);
    CHECK(px_eq(img, 100, 80, want, 1));
    /* The square fits the height: 160 - 2 * 16 = 128 pixels, centred. */
    CHECK(px_eq(img, 100, 80 - 60, want, 1));
    CHECK(px_eq(img, 100 - 60, 80 + 60, want, 1));
    CHECK(px_eq(img, 100, 80 - 68, o.background, 0));
    CHECK(px_eq(img, 100 - 68, 80, o.background, 0));
    CHECK(px_eq(img, 0, 0, o.background, 0));
    CHECK(px_eq(img, 199, 159, o.background, 0));
    CHECK(px_eq(img, 199, 0, o.background, 0));
    /* A light straight from the viewer gives the base colour itself. */
    o.light[0] = o.light[1] = 0;
    o.light[2] = 1;
    CHECK_EQ_INT(fct_render_mesh(img, m, &o), 0);
    CHECK(px_eq(img, 100, 80, o.base_color, 0));
    /* Ambient 1: flat base colour whatever the light. */
    o.light[0] = 1, o.light[2] = 0;
    o.ambient = 1;
    CHECK_EQ_INT(fct_render_mesh(img, m, &o), 0);
    CHECK(px_eq(img, 100, 80, o.base_color, 0));
    fct_image_free(img);
    fct_mesh_free(m);
}

static void test_cube_iso_faces(void)
{
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_gen_box(&m, 2, 2, 2, 1), 0);
    /* Turn the cube over so every triangle is seen from its back: shading
     * must not depend on orientation. */
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 1)
            for (uint32_t t = 0; t < m->n_triangles; t++) {
                uint32_t tmp = m->triangles[3 * t + 1];
                m->triangles[3 * t + 1] = m->triangles[3 * t + 2];
                m->triangles[3 * t + 2] = tmp;
            }
        fct_render_opts o;
        fct_render_opts_default(&o);
        o.supersample = 1;
        fct_image *img = NULL;
        CHECK_EQ_INT(fct_image_new(&img, 300, 300, NULL), 0);
        CHECK_EQ_INT(fct_render_mesh(img, m, &o), 0);
        double r[3], u[3], f[3];
        iso_basis(r, u, f);
        static const double ny[3] = {0, 1, 0}, nx[3] = {1, 0, 0}, nz[3] = {0, 0, 1};
        uint8_t top[3], right[3], left[3];
        shade_rgb(o.base_color, expected_shade(ny, r, u, f, o.light, o.ambient), top);
        shade_rgb(o.base_color, expected_shade(nx, r, u, f, o.light, o.ambient), right);
        shade_rgb(o.base_color, expected_shade(nz, r, u, f, o.light, o.ambient), left);
        /* The centre of the picture is the corner (1,1,1); the top face is
         * above it, +x to the lower right, +z to the lower left. */
        CHECK(px_eq(img, 150, 150 - 40, top, 1));
        CHECK(px_eq(img, 150 + 40, 150 + 30, right, 1));
        CHECK(px_eq(img, 150 - 40, 150 + 30, left, 1));
        CHECK(px_eq(img, 2, 2, o.background, 0));
        CHECK(px_eq(img, 297, 297, o.background, 0));
        fct_image_free(img);
    }
    fct_mesh_free(m);
}

/* A hand-made polygonization of the unit-subdivision box: one region per
 * side (found from the triangle normals), each side's loop its 4 corners. */
typedef struct cube_poly {
    uint32_t tri_region[12], region_loops[7], loop_offsets[7], loop_verts[24], vsrc[8];
    fct_poly_view v;
} cube_poly;

static int dominant_side(const fct_mesh *m, uint32_t t)
{
    const uint32_t *v = m->triangles + 3 * t;
    double c[3] = {0, 0, 0};
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) c[k] += m->positions[3 * v[i] + k] / 3;
    /* Side of the box the triangle lies on: the coordinate at +-1 shared by
     * all three corners. */
    for (int k = 0; k < 3; k++) {
        int same = 1;
        for (int i = 1; i < 3; i++)
            if (m->positions[3 * v[i] + k] != m->positions[3 * v[0] + k]) same = 0;
        if (same) return 2 * k + (m->positions[3 * v[0] + k] > 0);
    }
    return -1;
}

static void make_cube_poly(cube_poly *cp, const fct_mesh *m)
{
    memset(cp, 0, sizeof *cp);
    for (uint32_t t = 0; t < 12; t++) cp->tri_region[t] = (uint32_t)dominant_side(m, t);
    for (uint32_t r = 0; r < 6; r++) {
        cp->region_loops[r] = r;
        cp->loop_offsets[r] = 4 * r;
        /* Corners of side r in cyclic order around the side's centre. */
        int k = (int)r / 2;
        double sign = r % 2 ? 1 : -1;
        int a = (k + 1) % 3, b = (k + 2) % 3;
        static const double ca[4] = {-1, 1, 1, -1}, cb[4] = {-1, -1, 1, 1};
        for (int c = 0; c < 4; c++) {
            for (uint32_t i = 0; i < 8; i++) {
                const double *p = m->positions + 3 * i;
                if (p[k] == sign && p[a] == ca[c] && p[b] == cb[c]) cp->loop_verts[4 * r + c] = i;
            }
        }
    }
    cp->region_loops[6] = 6;
    cp->loop_offsets[6] = 24;
    for (uint32_t i = 0; i < 8; i++) cp->vsrc[i] = i;
    fct_poly_view *v = &cp->v;
    v->n_regions = 6;
    v->n_loops = 6;
    v->polygon_space = 24;
    v->n_vertices = 8;
    v->n_triangles = 12;
    v->tri_region = cp->tri_region;
    v->region_loops = cp->region_loops;
    v->loop_offsets = cp->loop_offsets;
    v->loop_verts = cp->loop_verts;
    v->vertex_source = cp->vsrc;
    v->vertices = m->positions;
}

static void test_poly_colours_and_lines(void)
{
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_gen_box(&m, 2, 2, 2, 1), 0);
    CHECK_EQ_INT(m->n_vertices, 8);
    cube_poly cp;
    make_cube_poly(&cp, m);
    for (uint32_t t = 0; t < 12; t++) CHECK(cp.tri_region[t] < 6);
    fct_render_opts o;
    fct_render_opts_default(&o);
    o.view = FCT_RENDER_VIEW_FRONT;
    o.supersample = 1;
    o.margin = 0.1;
    o.line_width = 3;
    fct_image *img = NULL;
    CHECK_EQ_INT(fct_image_new(&img, 200, 200, NULL), 0);
    CHECK_EQ_INT(fct_render_poly(img, m, &cp.v, &o), 0);
    /* Region 5 is the +z side. */
    uint8_t base[3], want[3];
    fct_render_region_color(base, 5);
    static const double r[3] = {1, 0, 0}, u[3] = {0, 1, 0}, f[3] = {0, 0, 1};
    shade_rgb(base, expected_shade(f, r, u, f, o.light, o.ambient), want);
    CHECK(px_eq(img, 100, 100, want, 1));
    CHECK(px_eq(img, 60, 130, want, 1));
    /* The outline runs along the square's sides: x, y in [20, 180]. */
    CHECK(px_eq(img, 20, 100, o.line_color, 0));
    CHECK(px_eq(img, 100, 179, o.line_color, 0));
    CHECK(px_eq(img, 179, 60, o.line_color, 0));
    CHECK(px_eq(img, 5, 100, o.background, 0));
    /* The diagonal of the front quad is inside one region: no line there. */
    CHECK(px_eq(img, 70, 70, want, 1));
    CHECK(px_eq(img, 130, 130, want, 1));

    /* Side by side: grey input on the left, colours on the right, same
     * framing (each half 100 wide). */
    o.show = FCT_RENDER_SHOW_BOTH;
    CHECK_EQ_INT(fct_render_poly(img, m, &cp.v, &o), 0);
    uint8_t grey[3];
    shade_rgb(o.base_color, expected_shade(f, r, u, f, o.light, o.ambient), grey);
    CHECK(px_eq(img, 50, 100, grey, 1));
    CHECK(px_eq(img, 150, 100, want, 1));
    o.show = FCT_RENDER_SHOW_ORIGINAL;
    CHECK_EQ_INT(fct_render_poly(img, m, &cp.v, &o), 0);
    CHECK(px_eq(img, 100, 100, grey, 1));
    CHECK(px_eq(img, 20, 100, grey, 1)); /* no outline on the input */

    /* A view that does not belong to the mesh is refused. */
    cp.v.n_triangles = 11;
    o.show = FCT_RENDER_SHOW_POLY;
    CHECK_EQ_INT(fct_render_poly(img, m, &cp.v, &o), FCT_ERR_INVALID);
    cp.v.n_triangles = 12;
    cp.tri_region[3] = 6;
    CHECK_EQ_INT(fct_render_poly(img, m, &cp.v, &o), FCT_ERR_INVALID);
    fct_image_free(img);
    fct_mesh_free(m);
}

static void test_iso_edge_lines_depth(void)
{
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_gen_box(&m, 2, 2, 2, 1), 0);
    cube_poly cp;
    make_cube_poly(&cp, m);
    fct_render_opts o;
    fct_render_opts_default(&o);
    o.supersample = 1;
    o.line_width = 3;
    fct_image *img = NULL;
    CHECK_EQ_INT(fct_image_new(&img, 300, 300, NULL), 0);
    CHECK_EQ_INT(fct_render_poly(img, m, &cp.v, &o), 0);
    /* The three visible edges meet at the centre (corner (1,1,1)); the
     * hidden corner (-1,-1,-1) projects to the centre too but its edges are
     * behind the faces: along the vertical edge from the centre down (the
     * edge x = z = 1) pixels are dark; halfway up the top face (where the
     * hidden edge x = z = -1 runs behind) they are not. */
    CHECK(px_eq(img, 150, 150 + 40, o.line_color, 0));
    uint8_t base[3], top[3];
    fct_render_region_color(base, 3); /* the +y side */
    double r[3], u[3], f[3];
    iso_basis(r, u, f);
    static const double ny[3] = {0, 1, 0};
    shade_rgb(base, expected_shade(ny, r, u, f, o.light, o.ambient), top);
    CHECK(px_eq(img, 150, 150 - 40, top, 1));
    CHECK(px_eq(img, 150, 150 - 80, top, 1));
    fct_image_free(img);
    fct_mesh_free(m);
}

static void test_deterministic_and_supersampled(void)
{
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_gen_torus(&m, 2, 0.6, 40, 20), 0);
    fct_render_opts o;
    fct_render_opts_default(&o);
    o.supersample = 3;
    o.face_edges = 1;
    uint8_t *a = NULL, *b = NULL;
    size_t na = 0, nb = 0;
    CHECK_EQ_INT(fct_render_png_memory(&a, &na, m, NULL, 320, 240, &o), 0);
    CHECK_EQ_INT(fct_render_png_memory(&b, &nb, m, NULL, 320, 240, &o), 0);
    CHECK(na > 100 && na == nb && memcmp(a, b, na) == 0);
    free(a);
    free(b);
    /* Anti-aliasing produces in-between shades along the silhouette. */
    fct_image *img = NULL;
    CHECK_EQ_INT(fct_image_new(&img, 320, 240, NULL), 0);
    o.face_edges = 0;
    CHECK_EQ_INT(fct_render_mesh(img, m, &o), 0);
    uint32_t mixed = 0, bg = 0;
    for (uint32_t y = 0; y < 240; y++)
        for (uint32_t x = 0; x < 320; x++) {
            const uint8_t *p = fct_image_px(img, x, y);
            if (p[0] == 255 && p[1] == 255 && p[2] == 255) bg++;
            else if (p[0] > 200) mixed++;
        }
    CHECK(bg > 10000 && bg < 320u * 240u);
    CHECK(mixed > 50);
    fct_image_free(img);
    fct_mesh_free(m);
}

static void test_face_colours(void)
{
    /* A coloured two-triangle square: each input face keeps its colour. */
    static const double pos[] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
    static const uint32_t idx[] = {0, 1, 2, 0, 2, 3};
    static const uint8_t col[] = {255, 0, 0, 255, 0, 0, 255, 255};
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 4, pos, 2, NULL, idx, col), 0);
    fct_render_opts o;
    fct_render_opts_default(&o);
    o.view = FCT_RENDER_VIEW_FRONT;
    o.supersample = 1;
    o.ambient = 1;
    fct_image *img = NULL;
    CHECK_EQ_INT(fct_image_new(&img, 100, 100, NULL), 0);
    CHECK_EQ_INT(fct_render_mesh(img, m, &o), 0);
    static const uint8_t red[3] = {255, 0, 0}, blue[3] = {0, 0, 255};
    CHECK(px_eq(img, 70, 70, red, 0));  /* lower right: triangle 0 */
    CHECK(px_eq(img, 30, 30, blue, 0)); /* upper left: triangle 1 */
    o.face_colors = 0;
    CHECK_EQ_INT(fct_render_mesh(img, m, &o), 0);
    CHECK(px_eq(img, 70, 70, o.base_color, 0));
    fct_image_free(img);
    fct_mesh_free(m);
}

static void test_region_colours(void)
{
    uint8_t a[3], b[3];
    int distinct = 1;
    for (uint32_t r = 0; r < 64; r++) {
        fct_render_region_color(a, r);
        fct_render_region_color(b, r + 1);
        int d = abs(a[0] - b[0]) + abs(a[1] - b[1]) + abs(a[2] - b[2]);
        if (d < 40) distinct = 0;
    }
    CHECK(distinct);
    fct_render_region_color(a, 7);
    fct_render_region_color(b, 7);
    CHECK(memcmp(a, b, 3) == 0);
}

static void test_views_parse(void)
{
    fct_render_view v;
    CHECK_EQ_INT(fct_render_view_parse(&v, "top"), 0);
    CHECK_EQ_INT(v, FCT_RENDER_VIEW_TOP);
    CHECK_EQ_INT(fct_render_view_parse(&v, "side"), 0);
    CHECK_EQ_INT(v, FCT_RENDER_VIEW_SIDE);
    CHECK_EQ_INT(fct_render_view_parse(&v, "diagonal"), FCT_ERR_INVALID);
    CHECK_STR_CONTAINS(fct_last_error(), "diagonal");
    CHECK(!strcmp(fct_render_view_name(FCT_RENDER_VIEW_FRONT), "front"));
}

FCT_TESTS(TEST(test_cube_front), TEST(test_cube_iso_faces), TEST(test_poly_colours_and_lines),
          TEST(test_iso_edge_lines_depth), TEST(test_deterministic_and_supersampled),
          TEST(test_face_colours), TEST(test_region_colours), TEST(test_views_parse))
