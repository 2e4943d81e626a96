/* RGB images and their PNG encoding through libpng. */
#include "facet_render.h"

#include <errno.h>
#include <png.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>

int fct_image_new(fct_image **out, uint32_t width, uint32_t height, const uint8_t bg[3])
{
    *out = NULL;
    if (width < 1 || height < 1 || width > FCT_IMAGE_MAX_SIDE || height > FCT_IMAGE_MAX_SIDE)
        return fct_error_set(FCT_ERR_INVALID, "image size %ux%u out of range 1..%u", width, height,
                             FCT_IMAGE_MAX_SIDE);
    fct_image *img = malloc(sizeof *img);
    uint8_t *rgb = malloc(3 * (size_t)width * height);
    if (!img || !rgb) {
        free(img);
        free(rgb);
        return fct_error_set(FCT_ERR_NOMEM, "out of memory for a %ux%u image", width, height);
    }
    img->width = width;
    img->height = height;
    img->rgb = rgb;
    static const uint8_t white[3] = {255, 255, 255};
    fct_image_fill_rect(img, 0, 0, (int)width, (int)height, bg ? bg : white);
    *out = img;
    return FCT_OK;
}

void fct_image_free(fct_image *img)
{
    if (!img) return;
    free(img->rgb);
    free(img);
}

void fct_image_fill_rect(fct_image *img, int x, int y, int w, int h, const uint8_t rgb[3])
{
    /* In 64 bits x + w cannot overflow for any ints, so a rectangle reaching
     * past INT_MAX is still clipped, not wrapped. */
    int64_t x0 = x < 0 ? 0 : x, y0 = y < 0 ? 0 : y;
    int64_t x1 = (int64_t)x + w, y1 = (int64_t)y + h;
    if (x1 > img->width) x1 = img->width;
    if (y1 > img->height) y1 = img->height;
    for (int64_t j = y0; j < y1; j++) {
        uint8_t *p = fct_image_px(img, (uint32_t)x0, (uint32_t)j);
        for (int64_t i = x0; i < x1; i++, p += 3) {
            p[0] = rgb[0];
            p[1] = rgb[1];
            p[2] = rgb[2];
        }
    }
}

void fct_image_blit(fct_image *dst, const fct_image *src, int x, int y)
{
    /* The destination rectangle [x, x + src->width) x [y, y + src->height)
     * clipped to dst, in 64 bits: -INT_MIN and INT_MAX + width do not fit
     * an int. */
    int64_t dx0 = x < 0 ? 0 : x, dy0 = y < 0 ? 0 : y;
    int64_t dx1 = (int64_t)x + src->width, dy1 = (int64_t)y + src->height;
    if (dx1 > dst->width) dx1 = dst->width;
    if (dy1 > dst->height) dy1 = dst->height;
    if (dx1 <= dx0 || dy1 <= dy0) return;
    size_t row = 3 * (size_t)(dx1 - dx0);
    /* src may be dst: memmove for overlap within a row, and bottom-up when
     * moving down so no source row is overwritten before it is read. */
    int up = src->rgb == dst->rgb && y > 0;
    for (int64_t k = 0; k < dy1 - dy0; k++) {
        int64_t j = up ? dy1 - 1 - k : dy0 + k;
        memmove(fct_image_px(dst, (uint32_t)dx0, (uint32_t)j),
                fct_image_px(src, (uint32_t)(dx0 - x), (uint32_t)(j - y)), row);
    }
}

/* ---- PNG writing ---------------------------------------------------------- */

typedef struct png_sink {
    FILE *fp;     /* file output, or */
    uint8_t *buf; /* memory output */
    size_t len, cap;
    int failed;
} png_sink;

static void sink_write(png_structp png, png_bytep data, png_size_t n)
{
    png_sink *s = png_get_io_ptr(png);
    if (s->failed) return;
    if (s->fp) {
        if (fwrite(data, 1, n, s->fp) != n) s->failed = 1;
        return;
    }
    if (s->len + n > s->cap) {
        size_t cap = s->cap ? s->cap : 4096;
        while (cap < s->len + n) cap *= 2;
        uint8_t *nb = realloc(s->buf, cap);
        if (!nb) {
            s->failed = 1;
            return;
        }
        s->buf = nb;
        s->cap = cap;
    }
    memcpy(s->buf + s->len, data, n);
    s->len += n;
}

static void sink_flush(png_structp png)
{
    png_sink *s = png_get_io_ptr(png);
    if (s->fp && fflush(s->fp) != 0) s->failed = 1;
}

static void png_err(png_structp png, png_const_charp msg)
{
    char *dst = png_get_error_ptr(png);
    snprintf(dst, 128, "%s", msg);
    png_longjmp(png, 1);
}

static void png_warn(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg;
}

/* Encode img through libpng into the sink; returns 0 or a status (message
 * set, without the destination's name). */
static int encode_png(const fct_image *img, png_sink *sink)
{
    char msg[128] = "";
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, msg, png_err, png_warn);
    if (!png) return fct_error_set(FCT_ERR_NOMEM, "cannot start the png encoder");
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_write_struct(&png, NULL);
        return fct_error_set(FCT_ERR_NOMEM, "cannot start the png encoder");
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return fct_error_set(FCT_ERR_IO, "png encoder: %s", msg);
    }
    png_set_write_fn(png, sink, sink_write, sink_flush);
    /* Level 3: for rendered pictures about half the time of zlib's default
     * level 6 for files 5-25% larger.  No time chunk, so the bytes are
     * deterministic. */
    png_set_compression_level(png, 3);
    png_set_IHDR(png, info, img->width, img->height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (uint32_t y = 0; y < img->height; y++) png_write_row(png, fct_image_px(img, 0, y));
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    if (sink->failed) return fct_error_set(FCT_ERR_IO, "write failed: %s", strerror(errno));
    return FCT_OK;
}

int fct_image_write_png(const char *path, const fct_image *img)
{
    int to_stdout = !strcmp(path, "-");
    FILE *fp = to_stdout ? stdout : fopen(path, "wb");
    if (!fp) return fct_error_set(FCT_ERR_IO, "cannot write '%s': %s", path, strerror(errno));
    png_sink sink = {fp, NULL, 0, 0, 0};
    int rc = encode_png(img, &sink);
    if (!to_stdout && fclose(fp) != 0 && rc == FCT_OK)
        rc = fct_error_set(FCT_ERR_IO, "write failed: %s", strerror(errno));
    if (rc) {
        char prefix[1100];
        snprintf(prefix, sizeof prefix, "cannot write '%s'", path);
        return fct_error_prefix(rc, prefix);
    }
    return FCT_OK;
}

int fct_image_png_memory(uint8_t **buf, size_t *len, const fct_image *img)
{
    *buf = NULL;
    *len = 0;
    png_sink sink = {NULL, NULL, 0, 0, 0};
    int rc = encode_png(img, &sink);
    if (rc == FCT_OK && sink.failed) rc = fct_error_set(FCT_ERR_NOMEM, "out of memory for a png");
    if (rc) {
        free(sink.buf);
        return rc;
    }
    *buf = sink.buf;
    *len = sink.len;
    return FCT_OK;
}

/* ---- PNG reading ---------------------------------------------------------- */

int fct_image_read_png(fct_image **out, const char *path)
{
    *out = NULL;
    if (!path || !*path) return fct_error_set(FCT_ERR_INVALID, "png: no path given");
    FILE *fp = fopen(path, "rb");
    if (!fp) return fct_error_set(FCT_ERR_IO, "cannot read '%s': %s", path, strerror(errno));
    char msg[128] = "";
    /* volatile: assigned between setjmp and a possible longjmp. */
    fct_image *volatile img = NULL;
    png_bytep *volatile rows = NULL;
    volatile int rc = FCT_OK;
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, msg, png_err, png_warn);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!png || !info) {
        rc = fct_error_set(FCT_ERR_NOMEM, "cannot start the png decoder");
        goto done;
    }
    if (setjmp(png_jmpbuf(png))) {
        fct_image_free(img);
        img = NULL;
        rc = fct_error_set(FCT_ERR_PARSE, "cannot read '%s': %s", path, msg);
        goto done;
    }
    png_init_io(png, fp);
    png_read_info(png, info);
    png_set_expand(png);
    png_set_strip_16(png);
    png_set_gray_to_rgb(png);
    png_color_16 white = {0, 255, 255, 255, 255};
    png_set_background(png, &white, PNG_BACKGROUND_GAMMA_SCREEN, 0, 1.0);
    png_read_update_info(png, info);
    uint32_t w = png_get_image_width(png, info), h = png_get_image_height(png, info);
    if (png_get_rowbytes(png, info) != 3 * (size_t)w) {
        rc = fct_error_set(FCT_ERR_UNSUPPORTED, "cannot read '%s': unsupported png layout", path);
        goto done;
    }
    fct_image *im = NULL;
    if (fct_image_new(&im, w, h, NULL)) {
        rc = fct_error_prefix(FCT_ERR_INVALID, "cannot read png");
        goto done;
    }
    img = im;
    png_bytep *rw = malloc(sizeof *rw * h);
    if (!rw) {
        rc = fct_error_set(FCT_ERR_NOMEM, "out of memory");
        goto done;
    }
    rows = rw;
    for (uint32_t y = 0; y < h; y++) rw[y] = fct_image_px(im, 0, y);
    png_read_image(png, rw);
    png_read_end(png, NULL);
done:
    if (png) png_destroy_read_struct(&png, info ? &info : NULL, NULL);
    free(rows);
    fclose(fp);
    if (rc) {
        fct_image_free(img);
        return rc;
    }
    *out = img;
    return FCT_OK;
}
