/* The text outputs.  SVG pictures and plots are well-formed XML (our strict
 * little checker, and xmllint when installed), hold the expected elements,
 * and paint back to front.  HTML pages carry their pictures inline as
 * base64 PNG that decodes back to the same bytes, escape text, mark hits and
 * misses, and report write errors. */
#include "facet_render.h"
#include "fct_test.h"

#include <ctype.h>
#include <stdarg.h>

/* ---- a strict little XML well-formedness checker ------------------------ */

static int is_name_char(int c)
{
    return isalnum(c) || c == '-' || c == '_' || c == ':' || c == '.';
}

/* Entities: the five predefined ones and numeric references. */
static const char *check_entity(const char *p)
{
    static const char *const names[] = {"&lt;", "&gt;", "&amp;", "&quot;", "&apos;"};
    for (int i = 0; i < 5; i++)
        if (!strncmp(p, names[i], strlen(names[i]))) return p + strlen(names[i]);
    if (p[1] == '#') {
        const char *q = p + 2;
        int hex = *q == 'x';
        if (hex) q++;
        const char *d = q;
        while (hex ? isxdigit((unsigned char)*q) : isdigit((unsigned char)*q)) q++;
        if (q > d && *q == ';') return q + 1;
    }
    return NULL;
}

/* Returns NULL when well-formed, else a static description. */
static const char *xml_check(const char *s)
{
    static char why[160];
    char stack[64][64];
    int depth = 0, roots = 0;
    const char *p = s;
    if (!strncmp(p, "<?xml", 5)) {
        p = strstr(p, "?>");
        if (!p) return "unterminated declaration";
        p += 2;
    }
    while (*p) {
        if (*p == '<') {
            if (!strncmp(p, "<!--", 4)) {
                const char *e = strstr(p + 4, "-->");
                if (!e) return "unterminated comment";
                p = e + 3;
                continue;
            }
            int closing = p[1] == '/';
            const char *q = p + 1 + closing;
            const char *n0 = q;
            while (is_name_char((unsigned char)*q)) q++;
            size_t nl = (size_t)(q - n0);
            if (nl == 0 || nl >= 64) return "bad tag name";
            if (closing) {
                while (isspace((unsigned char)*q)) q++;
                if (*q != '>') return "bad closing tag";
                if (depth == 0 || strncmp(stack[depth - 1], n0, nl) || stack[depth - 1][nl])
                    return "mismatched closing tag";
                depth--;
                p = q + 1;
                continue;
            }
            /* Attributes: name="value" with unique names. */
            char seen[32][64];
            int ns = 0;
            for (;;) {
                int space = 0;
                while (isspace((unsigned char)*q)) q++, space = 1;
                if (*q == '/' && q[1] == '>') {
                    q += 2;
                    if (depth == 0) roots++;
                    break;
                }
                if (*q == '>') {
                    if (depth == 64) return "too deep";
                    memcpy(stack[depth], n0, nl);
                    stack[depth][nl] = 0;
                    if (depth == 0) roots++;
                    depth++;
                    q++;
                    break;
                }
                if (!space) return "attribute without space";
                const char *a0 = q;
                while (is_name_char((unsigned char)*q)) q++;
                size_t al = (size_t)(q - a0);
                if (al == 0 || al >= 64 || *q != '=' || (q[1] != '"' && q[1] != '\''))
                    return "bad attribute";
                for (int i = 0; i < ns; i++)
                    if (!strncmp(seen[i], a0, al) && !seen[i][al]) return "duplicate attribute";
                if (ns < 32) {
                    memcpy(seen[ns], a0, al);
                    seen[ns++][al] = 0;
                }
                char quote = q[1];
                q += 2;
                while (*q && *q != quote) {
                    if (*q == '<') return "'<' in attribute";
                    if (*q == '&') {
                        q = check_entity(q);
                        if (!q) return "bad entity in attribute";
                        continue;
                    }
                    q++;
                }
                if (!*q) return "unterminated attribute";
                q++;
            }
            p = q;
        } else if (*p == '&') {
            p = check_entity(p);
            if (!p) return "bad entity";
        } else {
            if (depth == 0 && !isspace((unsigned char)*p)) return "text outside the root";
            p++;
        }
    }
    if (depth) {
        snprintf(why, sizeof why, "unclosed <%s>", stack[depth - 1]);
        return why;
    }
    return roots == 1 ? NULL : "not exactly one root element";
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

/* Check a written SVG file: our checker always, xmllint when present. */
static char *check_svg_file(const char *path)
{
    char *s = slurp(path);
    CHECK(s != NULL);
    if (!s) return NULL;
    const char *why = xml_check(s);
    CHECK_MSG(why == NULL, "%s: %s", path, why ? why : "");
    CHECK(strstr(s, "<svg xmlns=\"http://www.w3.org/2000/svg\"") != NULL);
    if (system("command -v xmllint >/dev/null 2>&1") == 0) {
        char cmd[4200];
        snprintf(cmd, sizeof cmd, "xmllint --noout '%s'", path);
        CHECK_MSG(system(cmd) == 0, "xmllint rejects %s", path);
    }
    return s;
}

static void test_checker_catches_errors(void)
{
    CHECK(xml_check("<a><b x=\"1\"/></a>") == NULL);
    CHECK(xml_check("<a><b></a></b>") != NULL);
    CHECK(xml_check("<a x=1/>") != NULL);
    CHECK(xml_check("<a>&nbsp;</a>") != NULL);
    CHECK(xml_check("<a>x & y</a>") != NULL);
    CHECK(xml_check("<a/><b/>") != NULL);
    CHECK(xml_check("<a x=\"1\" x=\"2\"/>") != NULL);
    CHECK(xml_check("<a>") != NULL);
    CHECK(xml_check("<a>&#60;&lt;</a>") == NULL);
}

static FILE *open_tmp(char *path, size_t cap, const char *name)
{
    fct_t_tmp_path(path, cap, name);
    FILE *fp = fopen(path, "wb");
    CHECK(fp != NULL);
    return fp;
}

static void test_mesh_svg(void)
{
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_gen_sphere(&m, 1, 8, 12), 0);
    char path[4096];
    FILE *fp = open_tmp(path, sizeof path, "render_mesh.svg");
    if (!fp) return;
    CHECK_EQ_INT(fct_render_svg(fp, m, NULL, 400, 300, NULL), 0);
    fclose(fp);
    char *s = check_svg_file(path);
    if (s) {
        CHECK_EQ_INT(count(s, "<path "), (int)m->n_triangles);
        CHECK(strstr(s, "width=\"400\" height=\"300\"") != NULL);
        free(s);
    }
    fct_mesh_free(m);
}

/* Two unit squares facing +z, the first at z = 1 (near), the second at
 * z = 0 and holed: the second square's region has an outer loop and a
 * hole loop (a hand-made polygonization). */
static void test_poly_svg_order_and_holes(void)
{
    static const double pos[] = {
        0,   0,   1, 1,   0,   1, 1,   1,   1, 0,   1,   1, /* near square, x 0..1 */
        0.5, 0,   0, 1.5, 0,   0, 1.5, 1,   0, 0.5, 1,   0, /* far square, x .5..1.5 */
        0.8, 0.3, 0, 1.2, 0.3, 0, 1.2, 0.7, 0, 0.8, 0.7, 0, /* hole corners */
    };
    static const uint32_t idx[] = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
    fct_mesh *m = NULL;
    CHECK_EQ_INT(fct_mesh_new_copy(&m, 12, pos, 4, NULL, idx, NULL), 0);
    uint32_t tri_region[4] = {0, 0, 1, 1}, region_loops[3] = {0, 1, 3};
    uint32_t loop_offsets[4] = {0, 4, 8, 12};
    uint32_t loop_verts[12] = {0, 1, 2, 3, 4, 5, 6, 7, 11, 10, 9, 8};
    uint32_t vsrc[12];
    for (uint32_t i = 0; i < 12; i++) vsrc[i] = i;
    double plane[8] = {0, 0, 1, -1, 0, 0, 1, 0}, area[2] = {1, 0.84};
    double normal[6] = {0, 0, 1, 0, 0, 1}, centroid[6] = {0.5, 0.5, 1, 1, 0.5, 0};
    fct_poly_view v = {.n_regions = 2,
                       .n_loops = 3,
                       .polygon_space = 12,
                       .n_vertices = 12,
                       .n_triangles = 4,
                       .tri_region = tri_region,
                       .region_loops = region_loops,
                       .loop_offsets = loop_offsets,
                       .loop_verts = loop_verts,
                       .vertices = pos,
                       .vertex_source = vsrc,
                       .plane = plane,
                       .area = area,
                       .normal = normal,
                       .centroid = centroid};
    fct_render_opts o;
    fct_render_opts_default(&o);
    o.view = FCT_RENDER_VIEW_FRONT;
    char path[4096];
    FILE *fp = open_tmp(path, sizeof path, "render_poly.svg");
    if (!fp) return;
    CHECK_EQ_INT(fct_render_svg(fp, m, &v, 300, 200, &o), 0);
    fclose(fp);
    char *s = check_svg_file(path);
    if (s) {
        CHECK_EQ_INT(count(s, "<path "), 2);
        /* Painter's order: the far (holed) square first, two subpaths. */
        const char *first = strstr(s, "<path ");
        const char *second = first ? strstr(first + 1, "<path ") : NULL;
        CHECK(first && second);
        if (first && second) {
            const char *end1 = strchr(first, '>');
            int moves = 0;
            for (const char *q = first; q < end1; q++) moves += *q == 'M';
            CHECK_EQ_INT(moves, 2);
            uint8_t c1[3];
            fct_render_region_color(c1, 1);
            /* Facing the viewer, the shade is ambient + (1 - ambient) L.z. */
            double L =
                sqrt(o.light[0] * o.light[0] + o.light[1] * o.light[1] + o.light[2] * o.light[2]);
            double sh = o.ambient + (1 - o.ambient) * o.light[2] / L;
            char want[32];
            snprintf(want, sizeof want, "fill=\"#%02x%02x%02x\"", (int)(c1[0] * sh + 0.5),
                     (int)(c1[1] * sh + 0.5), (int)(c1[2] * sh + 0.5));
            CHECK(strstr(first, want) != NULL && strstr(first, want) < end1);
            CHECK(strstr(s, "fill-rule=\"evenodd\"") != NULL);
        }
        free(s);
    }
    /* Loops pointing past the vertices are refused. */
    loop_verts[5] = 99;
    fp = open_tmp(path, sizeof path, "render_poly_bad.svg");
    if (fp) {
        CHECK_EQ_INT(fct_render_svg(fp, m, &v, 300, 200, &o), FCT_ERR_INVALID);
        fclose(fp);
    }
    fct_mesh_free(m);
}

static void test_plot_svg(void)
{
    double eps[4] = {1.0, 0.985, 0.945, 0.905}, C[4] = {1.0, 0.61, 0.45, 0.37};
    double dA[4] = {0, -0.54, -0.89, -1.69}, dV[4] = {0, -1.99, NAN, -5.47};
    char path[4096];
    FILE *fp = open_tmp(path, sizeof path, "render_sweep.svg");
    if (!fp) return;
    CHECK_EQ_INT(fct_plot_sweep_svg(fp, "Camel <sweep> & co", 4, eps, C, dA, dV), 0);
    fclose(fp);
    char *s = check_svg_file(path);
    if (s) {
        CHECK(strstr(s, "Camel &lt;sweep&gt; &amp; co") != NULL);
        CHECK(strstr(s, "Compression (eq. 2)") != NULL);
        CHECK(strstr(s, "Change in volume") != NULL);
        CHECK(strstr(s, "threshold eps") != NULL);
        /* One polyline for C and |%dA|, two for |%dV| (the NaN breaks it). */
        CHECK_EQ_INT(count(s, "<polyline"), 4);
        /* Ticks: x from 0.90 to 1.00 every 0.02; C from 0 to 1. */
        CHECK(strstr(s, ">0.90</text>") != NULL);
        CHECK(strstr(s, ">1.00</text>") != NULL);
        CHECK(strstr(s, ">0.0</text>") != NULL);
        /* Legends name the series. */
        CHECK(strstr(s, ">|%dA|</text>") != NULL);
        free(s);
    }
    /* eps decreases to the right: the 1.000 marker is left of the 0.905 one. */
    fp = open_tmp(path, sizeof path, "render_sweep_open.svg");
    if (fp) {
        CHECK_EQ_INT(fct_plot_sweep_svg(fp, NULL, 4, eps, C, dA, NULL), 0);
        fclose(fp);
        s = check_svg_file(path);
        if (s) {
            CHECK(strstr(s, "Change in volume") == NULL); /* no volume panel */
            const char *pl = strstr(s, "points=\"");
            double x0 = 0, y0, x3 = 0, y3;
            if (pl)
                CHECK(sscanf(pl + 8, "%lf,%lf %*f,%*f %*f,%*f %lf,%lf", &x0, &y0, &x3, &y3) == 4);
            CHECK(x0 < x3);
            free(s);
        }
    }
    double nanv[2] = {NAN, NAN};
    fp = open_tmp(path, sizeof path, "render_sweep_empty.svg");
    if (fp) {
        CHECK_EQ_INT(fct_plot_sweep_svg(fp, NULL, 2, nanv, nanv, nanv, nanv), FCT_ERR_INVALID);
        fclose(fp);
    }
}

static void test_sweep_several_models(void)
{
    /* Camel and Tiger of Table I; the second given as open (no volume). */
    double eps[4] = {1.0, 0.985, 0.945, 0.905};
    double C[8] = {1, 0.61, 0.45, 0.37, 1, 0.59, 0.40, 0.34};
    double dA[8] = {0, 0.54, 0.89, 1.69, 0, 0.28, 0.71, 2.41};
    double dV[8] = {0, 1.99, 5.76, 5.47, NAN, NAN, NAN, NAN};
    const char *names[2] = {"Camel", "Tiger"};
    char path[4096];
    FILE *fp = open_tmp(path, sizeof path, "render_sweep_models.svg");
    if (!fp) return;
    CHECK_EQ_INT(fct_plot_sweep_models_svg(fp, "Figs. 2-4", 2, names, 4, eps, C, dA, dV), 0);
    fclose(fp);
    char *s = check_svg_file(path);
    if (s) {
        CHECK_EQ_INT(count(s, "<polyline"), 2 + 2 + 1);
        CHECK_EQ_INT(count(s, ">Camel</text>"), 3);
        CHECK_EQ_INT(count(s, ">Tiger</text>"), 3);
        CHECK(strstr(s, "Change in volume") != NULL);
        free(s);
    }
    fp = open_tmp(path, sizeof path, "render_sweep_models_bad.svg");
    if (fp) {
        CHECK_EQ_INT(fct_plot_sweep_models_svg(fp, NULL, 0, names, 4, eps, C, dA, dV),
                     FCT_ERR_INVALID);
        fclose(fp);
    }
}

static void test_time_plot_and_general(void)
{
    double faces[5] = {25000, 26000, 53000, 70000, 140000};
    double secs[5] = {0.011, 0.012, 0.024, 0.033, 0.065};
    char path[4096];
    FILE *fp = open_tmp(path, sizeof path, "render_time.svg");
    if (!fp) return;
    CHECK_EQ_INT(fct_plot_time_svg(fp, "Fig. 5", 5, faces, secs), 0);
    fclose(fp);
    char *s = check_svg_file(path);
    if (s) {
        CHECK(strstr(s, "faces (thousands)") != NULL);
        CHECK(strstr(s, "time (ms)") != NULL);
        free(s);
    }
    /* Several series in one panel, several panels. */
    double x[3] = {1, 2, 3}, y1[3] = {1, 4, 9}, y2[3] = {2, 3, 5};
    fct_plot_series se[2] = {{"squares", 3, x, y1}, {"primes", 3, x, y2}};
    fct_plot_panel p[2] = {{"A", "x", "y", se, 2, 0, 0}, {NULL, NULL, NULL, se + 1, 1, 0, 0}};
    fp = open_tmp(path, sizeof path, "render_general.svg");
    if (!fp) return;
    CHECK_EQ_INT(fct_plot_svg(fp, NULL, p, 2, 300, 200), 0);
    fclose(fp);
    s = check_svg_file(path);
    if (s) {
        CHECK(strstr(s, "width=\"600\" height=\"200\"") != NULL);
        CHECK_EQ_INT(count(s, "<polyline"), 3);
        CHECK(strstr(s, ">squares</text>") && strstr(s, ">primes</text>"));
        free(s);
    }
}

/* ---- HTML pages ---------------------------------------------------------- */

static void test_base64_vectors(void)
{
    /* RFC 4648, section 10. */
    static const char *const in[] = {"", "f", "fo", "foo", "foob", "fooba", "foobar"};
    static const char *const out[] = {"",         "Zg==",     "Zm8=",    "Zm9v",
                                      "Zm9vYg==", "Zm9vYmE=", "Zm9vYmFy"};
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

static void test_results_page(void)
{
    fct_mesh *box = NULL, *ball = NULL;
    CHECK_EQ_INT(fct_gen_box(&box, 1, 2, 3, 2), 0);
    CHECK_EQ_INT(fct_gen_sphere(&ball, 1, 10, 16), 0);
    uint8_t *png[2] = {NULL, NULL};
    size_t len[2] = {0, 0};
    CHECK_EQ_INT(fct_render_png_memory(&png[0], &len[0], box, NULL, 160, 120, NULL), 0);
    CHECK_EQ_INT(fct_render_png_memory(&png[1], &len[1], ball, NULL, 160, 120, NULL), 0);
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
            if (d &&
                ((n == len[0] && !memcmp(d, png[0], n)) || (n == len[1] && !memcmp(d, png[1], n))))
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

FCT_TESTS(TEST(test_checker_catches_errors), TEST(test_mesh_svg),
          TEST(test_poly_svg_order_and_holes), TEST(test_plot_svg), TEST(test_sweep_several_models),
          TEST(test_time_plot_and_general), TEST(test_base64_vectors), TEST(test_results_page),
          TEST(test_eval_page), TEST(test_write_error))
