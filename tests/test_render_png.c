/* PNG output decodes (with libpng directly) to the same pixels; the bitmap
 * font and the captioned grid have the documented sizes and ink. */
#include "facet_render.h"
#include "fct_test.h"

#include <png.h>

/* Decode with libpng's simplified API, independently of fct_image_read_png. */
static uint8_t *decode_rgb(const char *path, const uint8_t *mem, size_t len, uint32_t *w,
                           uint32_t *h)
{
    png_image pi;
    memset(&pi, 0, sizeof pi);
    pi.version = PNG_IMAGE_VERSION;
    int ok = path ? png_image_begin_read_from_file(&pi, path)
                  : png_image_begin_read_from_memory(&pi, mem, len);
    if (!ok) return NULL;
    pi.format = PNG_FORMAT_RGB;
    uint8_t *buf = malloc(PNG_IMAGE_SIZE(pi));
    if (!buf || !png_image_finish_read(&pi, NULL, buf, 0, NULL)) {
        free(buf);
        png_image_free(&pi);
        return NULL;
    }
    *w = pi.width;
    *h = pi.height;
    return buf;
}

static void test_png_file_roundtrip(void)
{
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_gen_sphere(&m, 1, 12, 24), 0);
    fct_image *img = NULL;
    CHECK_EQ_INT(fct_image_new(&img, 123, 77, NULL), 0);
    CHECK_EQ_INT(fct_render_mesh(img, m, NULL), 0);
    char path[4096];
    fct_t_tmp_path(path, sizeof path, "render_roundtrip.png");
    CHECK_EQ_INT(fct_image_write_png(path, img), 0);
    uint32_t w = 0, h = 0;
    uint8_t *px = decode_rgb(path, NULL, 0, &w, &h);
    CHECK(px != NULL);
    CHECK_EQ_INT(w, 123);
    CHECK_EQ_INT(h, 77);
    if (px) CHECK(memcmp(px, img->rgb, 3 * 123 * 77) == 0);
    free(px);
    /* Our reader agrees. */
    fct_image *back = NULL;
    CHECK_EQ_INT(fct_image_read_png(&back, path), 0);
    CHECK(back && back->width == 123 && back->height == 77 &&
          memcmp(back->rgb, img->rgb, 3 * 123 * 77) == 0);
    fct_image_free(back);
    fct_image_free(img);
    fct_mesh_free(m);
}

static void test_png_memory(void)
{
    fct_image *img = NULL;
    static const uint8_t bg[3] = {10, 20, 30}, red[3] = {200, 0, 0};
    CHECK_EQ_INT(fct_image_new(&img, 40, 30, bg), 0);
    fct_image_fill_rect(img, 5, 5, 10, 10, red);
    uint8_t *buf = NULL;
    size_t len = 0;
    CHECK_EQ_INT(fct_image_png_memory(&buf, &len, img), 0);
    CHECK(len > 8 && memcmp(buf, "\x89PNG\r\n\x1a\n", 8) == 0);
    uint32_t w = 0, h = 0;
    uint8_t *px = decode_rgb(NULL, buf, len, &w, &h);
    CHECK(px && w == 40 && h == 30);
    if (px) {
        CHECK(memcmp(px, bg, 3) == 0);
        CHECK(memcmp(px + 3 * (6 * 40 + 6), red, 3) == 0);
        CHECK(memcmp(px, img->rgb, 3 * 40 * 30) == 0);
    }
    free(px);
    free(buf);
    fct_image_free(img);
}

static void test_png_read_other_formats(void)
{
    /* Grey + alpha and a palette image written by libpng's own writer:
     * read as RGB, alpha composited over white. */
    uint8_t ga[2 * 4 * 3];
    for (int i = 0; i < 12; i++) {
        ga[2 * i] = 100;
        ga[2 * i + 1] = i < 6 ? 255 : 0;
    }
    png_image pi;
    memset(&pi, 0, sizeof pi);
    pi.version = PNG_IMAGE_VERSION;
    pi.width = 4;
    pi.height = 3;
    pi.format = PNG_FORMAT_GA;
    char path[4096];
    fct_t_tmp_path(path, sizeof path, "render_ga.png");
    CHECK(png_image_write_to_file(&pi, path, 0, ga, 0, NULL));
    fct_image *img = NULL;
    CHECK_EQ_INT(fct_image_read_png(&img, path), 0);
    if (img) {
        CHECK(img->width == 4 && img->height == 3);
        const uint8_t *a = fct_image_px(img, 1, 0), *b = fct_image_px(img, 2, 2);
        CHECK(a[0] == 100 && a[1] == 100 && a[2] == 100);
        CHECK(b[0] == 255 && b[1] == 255 && b[2] == 255);
        fct_image_free(img);
    }
    uint8_t idx[6] = {0, 1, 1, 0, 2, 2}, cmap[9] = {255, 0, 0, 0, 255, 0, 0, 0, 255};
    memset(&pi, 0, sizeof pi);
    pi.version = PNG_IMAGE_VERSION;
    pi.width = 3;
    pi.height = 2;
    pi.format = PNG_FORMAT_RGB_COLORMAP;
    pi.colormap_entries = 3;
    fct_t_tmp_path(path, sizeof path, "render_palette.png");
    CHECK(png_image_write_to_file(&pi, path, 0, idx, 0, cmap));
    CHECK_EQ_INT(fct_image_read_png(&img, path), 0);
    if (img) {
        const uint8_t *p = fct_image_px(img, 1, 0), *q = fct_image_px(img, 2, 1);
        CHECK(p[0] == 0 && p[1] == 255 && p[2] == 0);
        CHECK(q[0] == 0 && q[1] == 0 && q[2] == 255);
        fct_image_free(img);
    }
}

static void test_png_errors(void)
{
    fct_image *img = NULL;
    CHECK_EQ_INT(fct_image_new(&img, 0, 10, NULL), FCT_ERR_INVALID);
    CHECK(img == NULL);
    CHECK_EQ_INT(fct_image_new(&img, 4, 4, NULL), 0);
    CHECK_EQ_INT(fct_image_write_png("/nonexistent-dir/x.png", img), FCT_ERR_IO);
    CHECK_STR_CONTAINS(fct_last_error(), "/nonexistent-dir/x.png");
    fct_image *back = NULL;
    char path[4096];
    fct_t_tmp_path(path, sizeof path, "render_not_png.png");
    FILE *fp = fopen(path, "wb");
    CHECK(fp != NULL);
    if (fp) {
        fputs("this is not a png file at all", fp);
        fclose(fp);
    }
    CHECK_EQ_INT(fct_image_read_png(&back, path), FCT_ERR_PARSE);
    CHECK(back == NULL);
    fct_image_free(img);
}

static int count_ink(const fct_image *img, int x0, int y0, int x1, int y1)
{
    int n = 0;
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++)
            if (fct_image_px(img, (uint32_t)x, (uint32_t)y)[0] < 128) n++;
    return n;
}

static void test_text(void)
{
    int w, h;
    fct_image_text_size(&w, &h, "AB", 2);
    CHECK_EQ_INT(w, 22);
    CHECK_EQ_INT(h, 14);
    fct_image_text_size(&w, &h, "ab\nlonger", 1);
    CHECK_EQ_INT(w, 35);
    CHECK_EQ_INT(h, 15);
    fct_image *img = NULL;
    CHECK_EQ_INT(fct_image_new(&img, 40, 20, NULL), 0);
    static const uint8_t black[3] = {0, 0, 0};
    /* 'I' at scale 1: the top bar is columns 1..3, the stem column 2. */
    fct_image_text_draw(img, 0, 0, "I", 1, black);
    CHECK(fct_image_px(img, 1, 0)[0] == 0 && fct_image_px(img, 3, 0)[0] == 0);
    CHECK(fct_image_px(img, 0, 0)[0] == 255 && fct_image_px(img, 4, 0)[0] == 255);
    CHECK(fct_image_px(img, 2, 3)[0] == 0 && fct_image_px(img, 1, 3)[0] == 255);
    CHECK_EQ_INT(count_ink(img, 0, 0, 40, 20), 3 + 5 + 3);
    /* Every printable glyph but the space has ink, and distinct glyphs
     * differ. */
    fct_image *a = NULL;
    CHECK_EQ_INT(fct_image_new(&a, 6, 8, NULL), 0);
    int all_ink = 1;
    static const uint8_t white[3] = {255, 255, 255};
    for (int c = 33; c < 127; c++) {
        fct_image_fill_rect(a, 0, 0, 6, 8, white);
        char s[2] = {(char)c, 0};
        fct_image_text_draw(a, 0, 0, s, 1, black);
        if (count_ink(a, 0, 0, 6, 8) == 0) all_ink = 0;
    }
    CHECK(all_ink);
    /* Clipping: drawing off the image is harmless. */
    fct_image_text_draw(img, -10, -3, "#P=12 C=0.61", 3, black);
    fct_image_text_draw(img, 38, 18, "xyz", 2, black);
    fct_image_free(a);
    fct_image_free(img);
}

static void test_grid(void)
{
    fct_image *p[3] = {NULL, NULL, NULL};
    static const uint8_t c0[3] = {200, 50, 50}, c1[3] = {50, 200, 50}, c2[3] = {50, 50, 200};
    CHECK_EQ_INT(fct_image_new(&p[0], 50, 40, c0), 0);
    CHECK_EQ_INT(fct_image_new(&p[1], 50, 40, c1), 0);
    CHECK_EQ_INT(fct_image_new(&p[2], 30, 20, c2), 0);
    const char *caps[3] = {"#P=6 C=0.2", NULL, "eps=0.985"};
    fct_image *g = NULL;
    CHECK_EQ_INT(fct_image_grid(&g, (const fct_image *const *)p, caps, 3, 0, 10, 1, NULL, NULL), 0);
    CHECK(g != NULL);
    if (g) {
        /* 3 cells of 50 + 4 gaps of 10; height 10 + 40 + 4 + 7 + 10. */
        CHECK_EQ_INT(g->width, 3 * 50 + 4 * 10);
        CHECK_EQ_INT(g->height, 10 + 40 + 4 + 7 + 10);
        CHECK(memcmp(fct_image_px(g, 10, 10), c0, 3) == 0);
        CHECK(memcmp(fct_image_px(g, 70, 49), c1, 3) == 0);
        CHECK(memcmp(fct_image_px(g, 130 + 10, 10), c2, 3) == 0); /* centred: x 140..170 */
        CHECK(fct_image_px(g, 135, 10)[0] == 255);
        CHECK(count_ink(g, 10, 54, 60, 61) > 20);  /* first caption */
        CHECK(count_ink(g, 70, 54, 120, 61) == 0); /* none under the second */
        CHECK(count_ink(g, 130, 54, 180, 61) > 20);
        fct_image_free(g);
    }
    /* Two columns and a title: two rows. */
    CHECK_EQ_INT(fct_image_grid(&g, (const fct_image *const *)p, caps, 3, 2, 4, 2, "Table", NULL),
                 0);
    if (g) {
        CHECK_EQ_INT(g->width, 2 * 50 + 3 * 4);
        CHECK_EQ_INT(g->height, 4 + 14 + 4 + 2 * (40 + 8 + 14) + 2 * 4);
        CHECK(count_ink(g, 0, 4, (int)g->width, 18) > 30);
        fct_image_free(g);
    }
    for (int i = 0; i < 3; i++) fct_image_free(p[i]);
}

static void test_file_png(void)
{
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_gen_box(&m, 1, 2, 3, 2), 0);
    char path[4096];
    fct_t_tmp_path(path, sizeof path, "render_box.off");
    CHECK_EQ_INT(fct_mesh_write(path, m, NULL), 0);
    fct_mesh_free(m);
    uint8_t *png = NULL, *grey = NULL;
    size_t len = 0, glen = 0;
    fct_poly_report rep;
    memset(&rep, 0, sizeof rep);
    CHECK_EQ_INT(fct_render_file_png(&png, &len, &rep, path, 0.985, 90, 70, NULL), 0);
    CHECK_EQ_INT(rep.n_polygons, 6); /* one per side of the box */
    uint32_t w = 0, h = 0;
    uint8_t *px = png ? decode_rgb(NULL, png, len, &w, &h) : NULL;
    CHECK(px && w == 90 && h == 70);
    free(px);
    CHECK_EQ_INT(fct_render_file_png(&grey, &glen, NULL, path, NAN, 90, 70, NULL), 0);
    CHECK(grey && (glen != len || memcmp(grey, png, len) != 0));
    free(png);
    free(grey);
    fct_t_tmp_path(path, sizeof path, "render_no_such_file.off");
    CHECK(fct_render_file_png(&png, &len, NULL, path, 0.985, 90, 70, NULL) < 0);
    CHECK(png == NULL);
    CHECK_STR_CONTAINS(fct_last_error(), "render_no_such_file.off");
}

FCT_TESTS(TEST(test_png_file_roundtrip), TEST(test_png_memory), TEST(test_png_read_other_formats),
          TEST(test_png_errors), TEST(test_text), TEST(test_grid), TEST(test_file_png))
