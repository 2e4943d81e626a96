/* Clipping at the ends of the int range: every int offset or size is handled
 * as the header says (no overflow, no stray write), checked pixel by pixel
 * against a 64-bit reference; text sizes saturate and the grid refuses what
 * is too large.  The suite's ASan+UBSan pass runs these too. */
#include "facet_render.h"
#include "fct_test.h"

#include <limits.h>

static const uint8_t bg[3] = {1, 2, 3}, red[3] = {255, 0, 0};

/* Pixel (i, j) of src is the colour (i, j, 200): every pixel differs. */
static fct_image *pattern(uint32_t w, uint32_t h)
{
    fct_image *img = NULL;
    if (fct_image_new(&img, w, h, NULL)) return NULL;
    for (uint32_t j = 0; j < h; j++)
        for (uint32_t i = 0; i < w; i++) {
            uint8_t *p = fct_image_px(img, i, j);
            p[0] = (uint8_t)i;
            p[1] = (uint8_t)j;
            p[2] = 200;
        }
    return img;
}

/* Count the pixels of img that are not what a rectangle [x, x+w) x [y, y+h)
 * filled with red over bg should leave. */
static int fill_errors(const fct_image *img, int x, int y, int w, int h)
{
    int bad = 0;
    for (uint32_t j = 0; j < img->height; j++)
        for (uint32_t i = 0; i < img->width; i++) {
            int in = (int64_t)i >= x && (int64_t)i < (int64_t)x + w && (int64_t)j >= y &&
                     (int64_t)j < (int64_t)y + h;
            bad += memcmp(fct_image_px(img, i, j), in ? red : bg, 3) != 0;
        }
    return bad;
}

static void test_fill_rect_extremes(void)
{
    static const int cases[][4] = {
        {10, 10, INT_MAX, INT_MAX}, /* reaches past INT_MAX: fills to the edges */
        {INT_MAX, INT_MAX, INT_MAX, INT_MAX},
        {INT_MAX - 5, 0, 10, 20},
        {INT_MIN, INT_MIN, INT_MAX, INT_MAX}, /* ends at -1: nothing */
        {INT_MIN, 0, INT_MAX, 20},
        {-1, -1, INT_MAX, INT_MAX}, /* the whole image */
        {INT_MIN, INT_MIN, 0, 0},
        {5, 5, INT_MIN, INT_MIN}, /* negative sizes: nothing */
        {-5, -5, 10, 10},
        {15, 12, 10, 10},
        {0, 0, 20, 20},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        fct_image *img = NULL;
        CHECK_EQ_INT(fct_image_new(&img, 20, 20, bg), 0);
        if (!img) continue;
        const int *k = cases[c];
        fct_image_fill_rect(img, k[0], k[1], k[2], k[3], red);
        CHECK_MSG(fill_errors(img, k[0], k[1], k[2], k[3]) == 0, "fill (%d, %d, %d, %d)", k[0],
                  k[1], k[2], k[3]);
        fct_image_free(img);
    }
    /* Pixel (19, 19) lies in the rectangle. */
    fct_image *img = NULL;
    CHECK_EQ_INT(fct_image_new(&img, 20, 20, bg), 0);
    if (img) {
        fct_image_fill_rect(img, 10, 10, INT_MAX, INT_MAX, red);
        CHECK(memcmp(fct_image_px(img, 19, 19), red, 3) == 0);
        CHECK(memcmp(fct_image_px(img, 9, 9), bg, 3) == 0);
        fct_image_free(img);
    }
}

/* Count the pixels of dst that are not what `before` with src's pixels
 * written at (x, y) should be. */
static int blit_errors(const fct_image *dst, const fct_image *before, const fct_image *src, int x,
                       int y)
{
    int bad = 0;
    for (uint32_t j = 0; j < dst->height; j++)
        for (uint32_t i = 0; i < dst->width; i++) {
            int64_t si = (int64_t)i - x, sj = (int64_t)j - y;
            const uint8_t *want = si >= 0 && si < src->width && sj >= 0 && sj < src->height
                                      ? fct_image_px(src, (uint32_t)si, (uint32_t)sj)
                                      : fct_image_px(before, i, j);
            bad += memcmp(fct_image_px(dst, i, j), want, 3) != 0;
        }
    return bad;
}

static const int offsets[][2] = {
    {INT_MAX - 5, 0},
    {INT_MIN, 0},
    {0, INT_MAX - 5},
    {0, INT_MIN},
    {INT_MAX, INT_MAX},
    {INT_MIN, INT_MIN},
    {INT_MIN, INT_MAX},
    {-6, -4},
    {-2, -1},
    {18, 19},
    {-7, 3},
    {0, 0},
    {5, 6},
    {20, 0},
    {0, 20},
    {-1, 1},
};

static void test_blit_extremes(void)
{
    fct_image *src = pattern(7, 5), *before = NULL;
    CHECK(src != NULL);
    CHECK_EQ_INT(fct_image_new(&before, 20, 20, bg), 0);
    if (!src || !before) goto done;
    for (size_t c = 0; c < sizeof offsets / sizeof offsets[0]; c++) {
        int x = offsets[c][0], y = offsets[c][1];
        fct_image *dst = NULL;
        CHECK_EQ_INT(fct_image_new(&dst, 20, 20, bg), 0);
        if (!dst) continue;
        fct_image_blit(dst, src, x, y);
        CHECK_MSG(blit_errors(dst, before, src, x, y) == 0, "blit at (%d, %d)", x, y);
        fct_image_free(dst);
    }
done:
    fct_image_free(before);
    fct_image_free(src);
}

/* A picture blitted onto itself reads every source
 * pixel before it is overwritten. */
static void test_blit_onto_itself(void)
{
    fct_image *ref = pattern(20, 20);
    CHECK(ref != NULL);
    if (!ref) return;
    for (size_t c = 0; c < sizeof offsets / sizeof offsets[0]; c++) {
        int x = offsets[c][0], y = offsets[c][1];
        fct_image *img = pattern(20, 20);
        CHECK(img != NULL);
        if (!img) continue;
        fct_image_blit(img, img, x, y);
        CHECK_MSG(blit_errors(img, ref, ref, x, y) == 0, "self-blit at (%d, %d)", x, y);
        fct_image_free(img);
    }
    fct_image_free(ref);
}

static void test_text_size_saturates(void)
{
    int w = 0, h = 0;
    /* 11 x 2^28 and 15 x 2^28 are over INT_MAX. */
    fct_image_text_size(&w, &h, "AB\nC", 1 << 28);
    CHECK_EQ_INT(w, INT_MAX);
    CHECK_EQ_INT(h, INT_MAX);
    fct_image_text_size(&w, &h, "", INT_MAX);
    CHECK_EQ_INT(w, 0);
    CHECK_EQ_INT(h, INT_MAX);
    /* Exact up to INT_MAX: 5 x 429496729 = 2147483645; 7 x 306783378 =
     * 2147483646. */
    fct_image_text_size(&w, &h, "A", INT_MAX / 5);
    CHECK_EQ_INT(w, 2147483645);
    CHECK_EQ_INT(h, INT_MAX);
    fct_image_text_size(&w, &h, "A", INT_MAX / 7);
    CHECK_EQ_INT(h, 2147483646);
    fct_image_text_size(&w, NULL, "AB", INT_MAX / 11 + 1);
    CHECK_EQ_INT(w, INT_MAX);
    fct_image_text_size(&w, &h, "AB\nC", 3); /* ordinary sizes unchanged */
    CHECK_EQ_INT(w, 33);
    CHECK_EQ_INT(h, 45);
}

/* glyph[c][r][k]: ink of unit (k, r) of character c, read from a drawing
 * at scale 1 (tested in test_render_png). */
static uint8_t glyph[128][7][5];

static void read_glyphs(void)
{
    fct_image *cell = NULL;
    if (fct_image_new(&cell, 6, 8, bg)) return;
    for (int c = 32; c < 127; c++) {
        char s[2] = {(char)c, 0};
        fct_image_fill_rect(cell, 0, 0, 6, 8, bg);
        fct_image_text_draw(cell, 0, 0, s, 1, red);
        for (int r = 0; r < 7; r++)
            for (int k = 0; k < 5; k++)
                glyph[c][r][k] = fct_image_px(cell, (uint32_t)k, (uint32_t)r)[0] == 255;
    }
    fct_image_free(cell);
}

/* Count the pixels of img (drawn over bg) that differ from `text` (printable
 * ASCII and '\n') drawn at (x, y) and scale s, worked out in 64 bits. */
static int text_errors(const fct_image *img, int x, int y, const char *text, int s)
{
    int bad = 0;
    for (uint32_t j = 0; j < img->height; j++)
        for (uint32_t i = 0; i < img->width; i++) {
            int ink = 0;
            int64_t line = 0, col = 0;
            for (const char *p = text; *p; p++) {
                if (*p == '\n') {
                    line++;
                    col = 0;
                    continue;
                }
                int64_t di = (int64_t)i - ((int64_t)x + 6 * (int64_t)s * col);
                int64_t dj = (int64_t)j - ((int64_t)y + 8 * (int64_t)s * line);
                col++;
                if (di < 0 || dj < 0 || di >= 5 * (int64_t)s || dj >= 7 * (int64_t)s) continue;
                ink |= glyph[(unsigned char)*p][dj / s][di / s];
            }
            bad += memcmp(fct_image_px(img, i, j), ink ? red : bg, 3) != 0;
        }
    return bad;
}

static void test_text_draw_extremes(void)
{
    read_glyphs();
    static const struct {
        int x, y, scale;
        const char *text;
    } cases[] = {
        /* The picture lies in the top-left unit of 'A', which has no ink;
         * 4 x 2^30, wrapped to 0, would paint it all. */
        {0, 0, 1 << 30, "A"},
        {0, -(1 << 30), 1 << 30, "A"}, /* row 1, column 0: all ink */
        {INT_MAX, INT_MAX, INT_MAX, "AB\nC\nWWWW\n##"},
        {INT_MIN, INT_MIN, INT_MAX, "AB\nC\nWWWW\n##"},
        {INT_MIN, 0, INT_MAX, "AB\nC"}, /* column 1 of 'A' at x = -1 */
        {0, INT_MIN, INT_MAX, "AB\nC\nWWWW"},
        {INT_MAX, 0, INT_MAX, "AB"},
        {-3, -10, INT_MAX / 2, "M\nW"},
        {INT_MIN, 0, 1, "########\nI"},
        {0, -8, 1, "########\nI"},
        {-9, 5, 2, "xy#\n\nQ"},
        {14, 14, 1, "WW\nWW"},
        {INT_MAX - 3, INT_MIN + 2, 3, "AB"},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        fct_image *img = NULL;
        CHECK_EQ_INT(fct_image_new(&img, 20, 20, bg), 0);
        if (!img) continue;
        fct_image_text_draw(img, cases[c].x, cases[c].y, cases[c].text, cases[c].scale, red);
        CHECK_MSG(text_errors(img, cases[c].x, cases[c].y, cases[c].text, cases[c].scale) == 0,
                  "'%s' at (%d, %d) scale %d", cases[c].text, cases[c].x, cases[c].y,
                  cases[c].scale);
        fct_image_free(img);
    }
    /* A case near the edge, and a reference check of the reference. */
    fct_image *img = NULL;
    CHECK_EQ_INT(fct_image_new(&img, 20, 20, bg), 0);
    if (img) {
        fct_image_text_draw(img, 0, 0, "A", INT_MAX / 2, red);
        CHECK(text_errors(img, 0, 0, "A", INT_MAX / 2) == 0);
        fct_image_text_draw(img, 0, -(1 << 30), "A", 1 << 30, red);
        CHECK(fct_image_px(img, 19, 19)[0] == 255 && fct_image_px(img, 0, 0)[0] == 255);
        fct_image_free(img);
    }
}

static void test_grid_refuses_cleanly(void)
{
    fct_image *p = NULL;
    CHECK_EQ_INT(fct_image_new(&p, 20, 20, bg), 0);
    if (!p) return;
    const fct_image *ims[1] = {p};
    const char *caps[1] = {"cap"};
    fct_image *g = (fct_image *)1;
    /* 4 x 2^29 and 7 x 2^29 pass INT_MAX. */
    CHECK_EQ_INT(fct_image_grid(&g, ims, caps, 1, 0, 2, 1 << 29, "t", NULL), FCT_ERR_LIMIT);
    CHECK(g == NULL);
    CHECK_STR_CONTAINS(fct_last_error(), "text at scale 536870912");
    g = (fct_image *)1;
    CHECK_EQ_INT(fct_image_grid(&g, ims, caps, 1, 0, 2, 1 << 29, NULL, NULL), FCT_ERR_LIMIT);
    CHECK(g == NULL);
    g = (fct_image *)1;
    CHECK_EQ_INT(fct_image_grid(&g, ims, NULL, 1, 0, 2, INT_MAX, "t", NULL), FCT_ERR_LIMIT);
    CHECK(g == NULL);
    g = (fct_image *)1;
    CHECK_EQ_INT(fct_image_grid(&g, ims, caps, 1, 0, INT_MAX, INT_MAX, "t", NULL), FCT_ERR_LIMIT);
    CHECK(g == NULL);
    g = (fct_image *)1;
    CHECK_EQ_INT(fct_image_grid(&g, ims, NULL, 1, 0, INT_MAX, 1, NULL, NULL), FCT_ERR_LIMIT);
    CHECK(g == NULL);
    CHECK_STR_CONTAINS(fct_last_error(), "padding of 2147483647 pixels");
    /* Just too large still gives the size. */
    CHECK_EQ_INT(fct_image_grid(&g, ims, NULL, 1, 0, 8183, 1, NULL, NULL), FCT_ERR_LIMIT);
    CHECK_STR_CONTAINS(fct_last_error(), "16386x16386 pixels");
    /* text_scale is unused without text: any value works. */
    CHECK_EQ_INT(fct_image_grid(&g, ims, NULL, 1, 0, 2, INT_MAX, NULL, NULL), 0);
    if (g) {
        CHECK_EQ_INT(g->width, 24);
        CHECK_EQ_INT(g->height, 24);
        fct_image_free(g);
    }
    /* The largest scale that fits: 20 + 4 s + 7 s <= 16384 at s = 1487. */
    CHECK_EQ_INT(fct_image_grid(&g, ims, caps, 1, 0, 0, 1487, NULL, NULL), 0);
    if (g) {
        CHECK_EQ_INT(g->height, 20 + 11 * 1487);
        fct_image_free(g);
    }
    CHECK_EQ_INT(fct_image_grid(&g, ims, caps, 1, 0, 0, 1488, NULL, NULL), FCT_ERR_LIMIT);
    fct_image_free(p);
}

/* Arrays the comments promise to check are checked, before anything is
 * written: a NULL picture array, a row without its result cards, no path. */
static void test_missing_arrays(void)
{
    fct_image *g = (fct_image *)1;
    CHECK_EQ_INT(fct_image_grid(&g, NULL, NULL, 1, 0, 2, 1, NULL, NULL), FCT_ERR_INVALID);
    CHECK(g == NULL);
    fct_image *png = (fct_image *)1;
    CHECK_EQ_INT(fct_image_read_png(&png, NULL), FCT_ERR_INVALID);
    CHECK(png == NULL);
    FILE *fp = tmpfile();
    CHECK(fp != NULL);
    if (!fp) return;
    const fct_html_row rows[1] = {{"class", NULL, NULL, 2}};
    CHECK_EQ_INT(fct_html_eval_write(fp, "t", 0, NULL, 0, NULL, rows, 1), FCT_ERR_INVALID);
    CHECK_STR_CONTAINS(fct_last_error(), "row 0 has no result cards");
    CHECK_EQ_INT(ftell(fp), 0);
    fclose(fp);
}

FCT_TESTS(TEST(test_fill_rect_extremes), TEST(test_blit_extremes), TEST(test_blit_onto_itself),
          TEST(test_text_size_saturates), TEST(test_text_draw_extremes),
          TEST(test_grid_refuses_cleanly), TEST(test_missing_arrays))
