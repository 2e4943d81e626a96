/* HTML pages: pictures inline as base64 PNG that decodes back to the same
 * bytes, text escaped, hits and misses marked, write errors reported. */
#include "facet_render.h"
#include "fct_test.h"

static void test_base64_vectors(void)
{
    /* RFC 4648, section 10. */
    static const char *const in[] = {"", "f", "fo", "foo", "foob", "fooba", "foobar"};
    static const char *const out[] = {"", "Zg==", "Zm8=", "Zm9v", "Zm9vYg==", "Zm9vYmE=",
                                      "Zm9vYmFy"};
    for (int i = 0; i < 7; i++) {
        char *s = fct_base64_encode((const uint8_t *)in[i], strlen(in[i]));
        CHECK_MSG(s && !strcmp(s, out[i]), "'%s' -> '%s'", in[i], s ? s : "(null)");
        free(s);
    }
    uint8_t all[256];
    for (int i = 0; i < 256; i++) all[i] = (uint8_t)i;
    char *s = fct_base64_encode(all, 256);
    CHECK(s && strlen(s) == 344 && !strncmp(s, "AAECAwQF", 8) && !strcmp(s + 336, "/P3+/w=="));
    free(s);
}

static int b64_value(char c)
{
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
}

/* Decode the base64 text starting at s up to the first '"'. */
static uint8_t *b64_decode(const char *s, size_t *len)
{
    const char *e = strchr(s, '"');
    if (!e) return NULL;
    size_t n = (size_t)(e - s);
    uint8_t *out = malloc(n / 4 * 3 + 3);
    size_t k = 0;
    uint32_t acc = 0;
    int bits = 0;
    for (size_t i = 0; i < n && s[i] != '='; i++) {
        int v = b64_value(s[i]);
        if (v < 0) {
            free(out);
            return NULL;
        }
        acc = acc << 6 | (uint32_t)v;
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out[k++] = (uint8_t)(acc >> bits);
        }
    }
    *len = k;
    return out;
}

static char *slurp(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) return NULL;
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    if (s && fread(s, 1, (size_t)n, fp) != (size_t)n) {
        free(s);
        s = NULL;
    }
    if (s) s[n] = 0;
    fclose(fp);
    return s;
}

static int count(const char *s, const char *needle)
{
    int n = 0;
    for (const char *p = s; (p = strstr(p, needle)); p++) n++;
    return n;
}

static void test_results_page(void)
{
    fct_mesh *box = NULL, *ball = NULL;
    CHECK_EQ_INT(fct_gen_box(&box, 1, 2, 3, 2), 0);
    CHECK_EQ_INT(fct_gen_sphere(&ball, 1, 10, 16), 0);
    uint8_t *png[2] = {NULL, NULL};
    size_t len[2] = {0, 0};
    CHECK_EQ_INT(fct_render_png_memory(box, NULL, 160, 120, NULL, &png[0], &len[0]), 0);
    CHECK_EQ_INT(fct_render_png_memory(ball, NULL, 160, 120, NULL, &png[1], &len[1]), 0);
    fct_html_card q = {png[0], len[0], 0, NAN, "box", "models/q<1>.off", "#P=6 C=0.02"};
    fct_html_card r[3] = {
        {png[0], len[0], 1, 0.0, "box", "models/box & co.off", NULL},
        {png[1], len[1], 2, 0.25, "ball", "models/ball.off", NULL},
        {NULL, 0, 3, 0.5, NULL, NULL, NULL},
    };
    char path[4096];
    fct_t_tmp_path(path, sizeof path, "render_results.html");
    FILE *fp = fopen(path, "wb");
    CHECK(fp != NULL);
    if (!fp) return;
    CHECK_EQ_INT(fct_html_results_write(fp, "Query <results>", &q, r, 3), 0);
    fclose(fp);
    char *s = slurp(path);
    CHECK(s != NULL);
    if (s) {
        CHECK(!strncmp(s, "<!DOCTYPE html>", 15));
        CHECK(strstr(s, "</html>") != NULL);
        CHECK(strstr(s, "Query &lt;results&gt;") != NULL);
        CHECK(strstr(s, "models/box &amp; co.off") != NULL);
        CHECK(strstr(s, "models/q&lt;1&gt;.off") != NULL);
        CHECK(strstr(s, "#P=6 C=0.02") != NULL);
        CHECK(strstr(s, "http://") == NULL && strstr(s, "https://") == NULL); /* no network */
        CHECK_EQ_INT(count(s, "<img "), 3);
        CHECK_EQ_INT(count(s, "class=\"card hit\""), 1);
        CHECK_EQ_INT(count(s, "class=\"card miss\""), 1);
        CHECK_EQ_INT(count(s, "class=\"card query\""), 1);
        CHECK_EQ_INT(count(s, "class=\"card\""), 1); /* no label: neither */
        CHECK(strstr(s, "d = 0.25") != NULL);
        /* Every embedded picture decodes to the PNG we gave. */
        int matched = 0;
        for (const char *p = s; (p = strstr(p, "data:image/png;base64,")); p++) {
            size_t n = 0;
            uint8_t *d = b64_decode(p + 22, &n);
            CHECK(d != NULL);
            if (d && ((n == len[0] && !memcmp(d, png[0], n)) || (n == len[1] && !memcmp(d, png[1], n))))
                matched++;
            free(d);
        }
        CHECK_EQ_INT(matched, 3);
        free(s);
    }
    free(png[0]);
    free(png[1]);
    fct_mesh_free(box);
    fct_mesh_free(ball);
}

static void test_eval_page(void)
{
    const char *cols[3] = {"class", "models", "P@1"};
    const char *cells[6] = {"box", "4", "1.00", "ball<>", "3", NULL};
    fct_html_card q = {NULL, 0, 0, NAN, "box", "a.off", NULL};
    fct_html_card res[2] = {{NULL, 0, 1, 0.1, "box", "b.off", NULL},
                            {NULL, 0, 2, 0.2, "ball", "c.off", NULL}};
    fct_html_row rows[1] = {{"class box", &q, res, 2}};
    char path[4096];
    fct_t_tmp_path(path, sizeof path, "render_eval.html");
    FILE *fp = fopen(path, "wb");
    CHECK(fp != NULL);
    if (!fp) return;
    CHECK_EQ_INT(fct_html_eval_write(fp, NULL, 3, cols, 2, cells, rows, 1), 0);
    fclose(fp);
    char *s = slurp(path);
    CHECK(s != NULL);
    if (s) {
        CHECK_EQ_INT(count(s, "<tr>"), 3);
        CHECK_EQ_INT(count(s, "<th>"), 3);
        CHECK(strstr(s, "<td>ball&lt;&gt;</td>") != NULL);
        CHECK(strstr(s, "<td></td>") != NULL);
        CHECK(strstr(s, "<h2>class box</h2>") != NULL);
        CHECK_EQ_INT(count(s, "class=\"card hit\""), 1);
        CHECK_EQ_INT(count(s, "class=\"card miss\""), 1);
        free(s);
    }
}

static void test_write_error(void)
{
    FILE *fp = fopen("/dev/full", "wb");
    if (!fp) FCT_SKIP("no /dev/full");
    fct_html_card r = {NULL, 0, 1, 0.5, "x", "y", NULL};
    CHECK_EQ_INT(fct_html_results_write(fp, "t", NULL, &r, 1), FCT_ERR_IO);
    CHECK_STR_CONTAINS(fct_last_error(), "html");
    fclose(fp);
}

FCT_TESTS(TEST(test_base64_vectors), TEST(test_results_page), TEST(test_eval_page),
          TEST(test_write_error))
