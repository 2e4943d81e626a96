/* Line plots as SVG: panels with nice ticks, grid, markers and a legend. */
#include "render_internal.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Our palette (colour, marker) per series, cycled. */
static const char *const palette[] = {"#2b6cb0", "#c53030", "#2f855a", "#b7791f",
                                      "#6b46c1", "#2c7a7b", "#97266d", "#4a5568"};
#define N_PALETTE (sizeof palette / sizeof palette[0])

typedef struct axis {
    double lo, hi, step; /* tick range and spacing */
    int decimals;        /* for tick labels */
} axis;

/* 1, 2 or 5 times a power of ten, close to `raw`. */
static double nice_step(double raw)
{
    double e = floor(log10(raw)), f = raw / pow(10, e);
    double n = f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10;
    return n * pow(10, e);
}

static void axis_fit(axis *a, double lo, double hi)
{
    if (!(hi > lo)) {
        double pad = lo != 0 ? fabs(lo) * 0.1 : 1;
        lo -= pad;
        hi += pad;
    }
    a->step = nice_step((hi - lo) / 5);
    a->lo = floor(lo / a->step + 1e-9) * a->step;
    a->hi = ceil(hi / a->step - 1e-9) * a->step;
    int d = (int)-floor(log10(a->step) + 1e-9);
    a->decimals = d < 0 ? 0 : d > 8 ? 8 : d;
}

static void svg_text(FILE *fp, double x, double y, const char *anchor, int size, const char *extra,
                     const char *s)
{
    fprintf(fp, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"%s\" font-size=\"%d\"%s%s>", x, y,
            anchor, size, extra ? " " : "", extra ? extra : "");
    fcti_xml_text(fp, s);
    fputs("</text>\n", fp);
}

static void marker(FILE *fp, int shape, double x, double y, const char *col)
{
    switch (shape % 4) {
    case 0:
        fprintf(fp, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3.2\" fill=\"%s\"/>\n", x, y, col);
        break;
    case 1:
        fprintf(fp, "<rect x=\"%.1f\" y=\"%.1f\" width=\"6\" height=\"6\" fill=\"%s\"/>\n", x - 3,
                y - 3, col);
        break;
    case 2:
        fprintf(fp, "<path d=\"M%.1f %.1fL%.1f %.1fL%.1f %.1fZ\" fill=\"%s\"/>\n", x, y - 4,
                x + 3.6, y + 2.6, x - 3.6, y + 2.6, col);
        break;
    default:
        fprintf(fp, "<path d=\"M%.1f %.1fL%.1f %.1fL%.1f %.1fL%.1f %.1fZ\" fill=\"%s\"/>\n", x,
                y - 4, x + 4, y, x, y + 4, x - 4, y, col);
    }
}

/* A panel's axes and plot area: data (x, y) maps to (mapx, mapy). */
typedef struct frame {
    const fct_plot_panel *p;
    axis ax, ay;
    double L, R, T, B; /* plot area inside the panel */
    double sx, sy;     /* units per data unit */
} frame;

static double mapx(const frame *f, double x)
{
    return f->p->x_reverse ? f->R - (x - f->ax.lo) * f->sx : f->L + (x - f->ax.lo) * f->sx;
}
static double mapy(const frame *f, double y) { return f->B - (y - f->ay.lo) * f->sy; }

/* Axes fitted to the finite points of panel p (0..1 when none), the plot
 * area of a W x H panel at (ox, oy). */
static void frame_fit(frame *f, const fct_plot_panel *p, double ox, double oy, double W, double H)
{
    double xlo = DBL_MAX, xhi = -DBL_MAX, ylo = DBL_MAX, yhi = -DBL_MAX;
    for (uint32_t s = 0; s < p->n_series; s++) {
        const fct_plot_series *se = &p->series[s];
        for (uint32_t i = 0; i < se->n; i++) {
            double x = se->x[i], y = se->y[i];
            if (!isfinite(x) || !isfinite(y)) continue;
            xlo = fmin(xlo, x), xhi = fmax(xhi, x), ylo = fmin(ylo, y), yhi = fmax(yhi, y);
        }
    }
    if (xlo > xhi) xlo = 0, xhi = 1, ylo = 0, yhi = 1;
    if (p->y_from_zero) ylo = fmin(ylo, 0), yhi = fmax(yhi, 0);
    f->p = p;
    axis_fit(&f->ax, xlo, xhi);
    axis_fit(&f->ay, ylo, yhi);
    f->L = ox + 62, f->R = ox + W - 22, f->T = oy + (p->title ? 34 : 14), f->B = oy + H - 46;
    f->sx = (f->R - f->L) / (f->ax.hi - f->ax.lo), f->sy = (f->B - f->T) / (f->ay.hi - f->ay.lo);
}

/* The title, the plot area, grid lines, ticks with their values and the
 * axis labels. */
static void draw_axes(FILE *fp, const frame *f, double ox, double oy)
{
    const fct_plot_panel *p = f->p;
    const axis ax = f->ax, ay = f->ay;
    const double L = f->L, R = f->R, T = f->T, B = f->B;
    if (p->title)
        svg_text(fp, (L + R) / 2, oy + 22, "middle", 14, "font-weight=\"bold\"", p->title);
    fprintf(fp,
            "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"#fbfbfd\" "
            "stroke=\"#333\" stroke-width=\"1\"/>\n",
            L, T, R - L, B - T);
    char buf[64];
    int nx = (int)floor((ax.hi - ax.lo) / ax.step + 0.5),
        ny = (int)floor((ay.hi - ay.lo) / ay.step + 0.5);
    for (int i = 0; i <= nx; i++) {
        double x = ax.lo + i * ax.step, X = mapx(f, x);
        if (i > 0 && i < nx)
            fprintf(fp, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#dde\"/>\n",
                    X, T, X, B);
        fprintf(fp, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#333\"/>\n", X,
                B, X, B + 5);
        snprintf(buf, sizeof buf, "%.*f", ax.decimals, fabs(x) < ax.step * 1e-6 ? 0.0 : x);
        svg_text(fp, X, B + 18, "middle", 11, NULL, buf);
    }
    for (int i = 0; i <= ny; i++) {
        double y = ay.lo + i * ay.step, Y = mapy(f, y);
        if (i > 0 && i < ny)
            fprintf(fp, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#dde\"/>\n",
                    L, Y, R, Y);
        fprintf(fp, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#333\"/>\n",
                L - 5, Y, L, Y);
        snprintf(buf, sizeof buf, "%.*f", ay.decimals, fabs(y) < ay.step * 1e-6 ? 0.0 : y);
        svg_text(fp, L - 8, Y + 4, "end", 11, NULL, buf);
    }
    if (p->xlabel) svg_text(fp, (L + R) / 2, B + 38, "middle", 12, NULL, p->xlabel);
    if (p->ylabel) {
        char tr[96];
        snprintf(tr, sizeof tr, "transform=\"rotate(-90 %.1f %.1f)\"", ox + 14, (T + B) / 2);
        svg_text(fp, ox + 14, (T + B) / 2, "middle", 12, tr, p->ylabel);
    }
}

/* Each series as a polyline (broken at non-finite points) with markers. */
static void draw_series(FILE *fp, const frame *f)
{
    const fct_plot_panel *p = f->p;
    for (uint32_t s = 0; s < p->n_series; s++) {
        const fct_plot_series *se = &p->series[s];
        const char *col = palette[s % N_PALETTE];
        int open = 0;
        for (uint32_t i = 0; i < se->n; i++) {
            double x = se->x[i], y = se->y[i];
            if (!isfinite(x) || !isfinite(y)) {
                if (open) fputs("\"/>\n", fp);
                open = 0;
                continue;
            }
            if (!open)
                fprintf(fp,
                        "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"2\" "
                        "stroke-linejoin=\"round\" points=\"",
                        col);
            fprintf(fp, "%s%.1f,%.1f", open ? " " : "", mapx(f, x), mapy(f, y));
            open = 1;
        }
        if (open) fputs("\"/>\n", fp);
        for (uint32_t i = 0; i < se->n; i++)
            if (isfinite(se->x[i]) && isfinite(se->y[i]))
                marker(fp, (int)s, mapx(f, se->x[i]), mapy(f, se->y[i]), col);
    }
}

/* Samples of the lines inside a legend box lw x lh at (cx, cy). */
static long legend_hits(const frame *f, double cx, double cy, double lw, double lh)
{
    const fct_plot_panel *p = f->p;
    long hits = 0;
    for (uint32_t s = 0; s < p->n_series; s++) {
        const fct_plot_series *se = &p->series[s];
        for (uint32_t i = 0; i < se->n; i++) {
            uint32_t j = i + 1 < se->n ? i + 1 : i;
            if (!isfinite(se->x[i]) || !isfinite(se->y[i]) || !isfinite(se->x[j]) ||
                !isfinite(se->y[j]))
                j = i;
            if (!isfinite(se->x[i]) || !isfinite(se->y[i])) continue;
            for (int k = 0; k <= 16; k++) {
                double t = k / 16.0;
                double X = mapx(f, se->x[i] + t * (se->x[j] - se->x[i]));
                double Y = mapy(f, se->y[i] + t * (se->y[j] - se->y[i]));
                if (X >= cx - 4 && X <= cx + lw + 4 && Y >= cy - 4 && Y <= cy + lh + 4) hits++;
            }
        }
    }
    return hits;
}

/* The legend, in the corner of the plot area where the lines pass least. */
static void draw_legend(FILE *fp, const frame *f)
{
    const fct_plot_panel *p = f->p;
    size_t longest = 1;
    for (uint32_t s = 0; s < p->n_series; s++)
        if (p->series[s].name && strlen(p->series[s].name) > longest)
            longest = strlen(p->series[s].name);
    double lw = 34 + 6.5 * (double)longest, lh = 8 + 18.0 * p->n_series;
    double best_x = f->R - lw - 8, best_y = f->T + 8;
    long best = -1;
    for (int corner = 0; corner < 4; corner++) {
        double cx = corner % 2 ? f->L + 8 : f->R - lw - 8,
               cy = corner < 2 ? f->T + 8 : f->B - lh - 8;
        long hits = legend_hits(f, cx, cy, lw, lh);
        if (best < 0 || hits < best) best = hits, best_x = cx, best_y = cy;
    }
    double lx = best_x, ly = best_y;
    fprintf(fp,
            "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"#fff\" "
            "fill-opacity=\"0.9\" stroke=\"#999\"/>\n",
            lx, ly, lw, lh);
    for (uint32_t s = 0; s < p->n_series; s++) {
        const char *col = palette[s % N_PALETTE];
        double y = ly + 16 + 18.0 * s;
        fprintf(fp,
                "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" "
                "stroke-width=\"2\"/>\n",
                lx + 6, y - 4, lx + 26, y - 4, col);
        marker(fp, (int)s, lx + 16, y - 4, col);
        svg_text(fp, lx + 30, y, "start", 11, NULL, p->series[s].name ? p->series[s].name : "");
    }
}

/* Draw one panel with its top-left corner at (ox, oy). */
static void panel_svg(FILE *fp, const fct_plot_panel *p, double ox, double oy, double W, double H)
{
    frame f;
    frame_fit(&f, p, ox, oy, W, H);
    int named = 0;
    for (uint32_t s = 0; s < p->n_series; s++)
        if (p->series[s].name) named = 1;
    fputs("<g>\n", fp);
    draw_axes(fp, &f, ox, oy);
    draw_series(fp, &f);
    if (named) draw_legend(fp, &f);
    fputs("</g>\n", fp);
}

int fct_plot_svg(FILE *fp, const char *title, const fct_plot_panel *panels, uint32_t n_panels,
                 uint32_t panel_w, uint32_t panel_h)
{
    if (!panels || n_panels == 0) return fct_error_set(FCT_ERR_INVALID, "plot: no panels");
    if (panel_w == 0) panel_w = 420;
    if (panel_h == 0) panel_h = 320;
    if (panel_w < 120 || panel_h < 100 || panel_w > 8192 || panel_h > 8192 || n_panels > 64)
        return fct_error_set(FCT_ERR_INVALID, "plot: panel size %ux%u out of range", panel_w,
                             panel_h);
    int any = 0;
    for (uint32_t k = 0; k < n_panels; k++)
        for (uint32_t s = 0; s < panels[k].n_series; s++)
            for (uint32_t i = 0; i < panels[k].series[s].n; i++)
                if (isfinite(panels[k].series[s].x[i]) && isfinite(panels[k].series[s].y[i]))
                    any = 1;
    if (!any) return fct_error_set(FCT_ERR_INVALID, "plot: no finite point to plot");
    double top = title ? 36 : 0;
    double W = (double)panel_w * n_panels, H = panel_h + top;
    fprintf(fp,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
            "viewBox=\"0 0 %.0f %.0f\" font-family=\"DejaVu Sans, Helvetica, Arial, "
            "sans-serif\" fill=\"#222\">\n"
            "<rect width=\"%.0f\" height=\"%.0f\" fill=\"#fff\"/>\n",
            W, H, W, H, W, H);
    if (title) svg_text(fp, W / 2, 25, "middle", 17, "font-weight=\"bold\"", title);
    for (uint32_t k = 0; k < n_panels; k++)
        panel_svg(fp, &panels[k], (double)panel_w * k, top, panel_w, panel_h);
    fputs("</svg>\n", fp);
    return fcti_stream_status(fp, "the plot");
}

int fct_plot_sweep_models_svg(FILE *fp, const char *title, uint32_t n_models,
                              const char *const *names, uint32_t n, const double *eps,
                              const double *compression, const double *dA, const double *dV)
{
    if (n == 0 || n_models == 0 || n_models > 64 || !eps || !compression || !dA)
        return fct_error_set(FCT_ERR_INVALID, "plot: empty sweep");
    size_t total = (size_t)n_models * n;
    double *abs_a = malloc(sizeof(double) * total), *abs_v = malloc(sizeof(double) * total);
    fct_plot_series *se = malloc(sizeof *se * 3 * n_models);
    if (!abs_a || !abs_v || !se) {
        free(abs_a);
        free(abs_v);
        free(se);
        return fct_error_set(FCT_ERR_NOMEM, "out of memory for the plot");
    }
    int have_v = 0;
    for (size_t i = 0; i < total; i++) {
        abs_a[i] = fabs(dA[i]);
        abs_v[i] = dV ? fabs(dV[i]) : NAN;
        if (isfinite(abs_v[i])) have_v = 1;
    }
    /* One series per model in each panel; with one unnamed model the series
     * are named after the measure. */
    fct_plot_series *sc = se, *sa = se + n_models, *sv = se + 2 * n_models;
    for (uint32_t k = 0; k < n_models; k++) {
        const char *name = names ? names[k] : NULL;
        size_t o = (size_t)k * n;
        sc[k] = (fct_plot_series){name ? name : "compression C", n, eps, compression + o};
        sa[k] = (fct_plot_series){name ? name : "|%dA|", n, eps, abs_a + o};
        sv[k] = (fct_plot_series){name ? name : "|%dV|", n, eps, abs_v + o};
    }
    fct_plot_panel panels[3] = {
        {"Compression (eq. 2)", "threshold eps", "C", sc, n_models, 1, 1},
        {"Change in surface area", "threshold eps", "|%dA|", sa, n_models, 1, 1},
        {"Change in volume", "threshold eps", "|%dV|", sv, n_models, 1, 1},
    };
    /* No volume panel when no model is closed. */
    int rc = fct_plot_svg(fp, title, panels, have_v ? 3 : 2, 0, 0);
    free(abs_a);
    free(abs_v);
    free(se);
    return rc;
}

int fct_plot_sweep_svg(FILE *fp, const char *title, uint32_t n, const double *eps,
                       const double *compression, const double *dA, const double *dV)
{
    return fct_plot_sweep_models_svg(fp, title, 1, NULL, n, eps, compression, dA, dV);
}

int fct_plot_time_svg(FILE *fp, const char *title, uint32_t n, const double *faces,
                      const double *seconds)
{
    if (n == 0 || !faces || !seconds) return fct_error_set(FCT_ERR_INVALID, "plot: no timings");
    double *kf = malloc(sizeof(double) * n), *ms = malloc(sizeof(double) * n);
    if (!kf || !ms) {
        free(kf);
        free(ms);
        return fct_error_set(FCT_ERR_NOMEM, "out of memory for the plot");
    }
    for (uint32_t i = 0; i < n; i++) {
        kf[i] = faces[i] / 1000.0;
        ms[i] = seconds[i] * 1000.0;
    }
    fct_plot_series s = {"polygonization", n, kf, ms};
    fct_plot_panel p = {"Run time against size", "faces (thousands)", "time (ms)", &s, 1, 0, 1};
    int rc = fct_plot_svg(fp, title, &p, 1, 560, 380);
    free(kf);
    free(ms);
    return rc;
}
