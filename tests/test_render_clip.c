/* Clipping at the ends of the int range: every int offset or size is handled
 * as the header says (no overflow, no stray write), checked pixel by pixel
 * against a 64-bit reference.  The suite's ASan+UBSan pass runs these too. */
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
        {-1, -1, INT_MAX, INT_MAX},           /* the whole image */
        {INT_MIN, INT_MIN, 0, 0},
        {5, 5, INT_MIN, INT_MIN},             /* negative sizes: nothing */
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
    /* The reviewer's case: pixel (19, 19) lies in the rectangle. */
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
static int blit_errors(const fct_image *dst, const fct_image *before, const fct_image *src,
                       int x, int y)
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
    {INT_MAX - 5, 0}, {INT_MIN, 0},       {0, INT_MAX - 5}, {0, INT_MIN},
    {INT_MAX, INT_MAX}, {INT_MIN, INT_MIN}, {INT_MIN, INT_MAX}, {-6, -4},
    {-2, -1},          {18, 19},           {-7, 3},            {0, 0},
    {5, 6},            {20, 0},            {0, 20},            {-1, 1},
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

/* A picture blitted onto itself (the reviewer's call) reads every source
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

FCT_TESTS(TEST(test_fill_rect_extremes), TEST(test_blit_extremes), TEST(test_blit_onto_itself))
