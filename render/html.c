/* Self-contained HTML pages: inline CSS, pictures as base64 data URIs. */
#include "render_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char css[] =
    ":root{--ink:#1f2933;--muted:#66788a;--line:#e3e8ef;--bg:#f4f6f9;--card:#fff;"
    "--hit:#2f855a;--miss:#c53030;--accent:#2b6cb0}\n"
    "*{box-sizing:border-box}\n"
    "body{margin:0;font-family:system-ui,-apple-system,'Segoe UI',Roboto,'DejaVu Sans',sans-serif;"
    "color:var(--ink);background:var(--bg);line-height:1.4}\n"
    "header{background:linear-gradient(135deg,#1e3a5f,#2b6cb0);color:#fff;padding:22px 32px}\n"
    "header h1{margin:0;font-size:24px;font-weight:650;letter-spacing:.2px}\n"
    "header p{margin:6px 0 0;opacity:.85;font-size:14px}\n"
    "main{padding:24px 32px;max-width:1400px;margin:0 auto}\n"
    "h2{font-size:17px;margin:28px 0 12px;color:#334e68;border-bottom:1px solid var(--line);"
    "padding-bottom:6px}\n"
    ".cards{display:grid;grid-template-columns:repeat(auto-fill,minmax(220px,1fr));gap:16px}\n"
    ".card{background:var(--card);border-radius:10px;box-shadow:0 1px 3px rgba(15,30,60,.12),"
    "0 4px 14px rgba(15,30,60,.06);overflow:hidden;border-top:4px solid var(--line);"
    "display:flex;flex-direction:column}\n"
    ".card.hit{border-top-color:var(--hit)}.card.miss{border-top-color:var(--miss)}\n"
    ".card.query{border-top-color:var(--accent)}\n"
    ".card img{display:block;width:100%;height:auto;background:#fff;"
    "border-bottom:1px solid var(--line)}\n"
    ".facts{padding:10px 12px 12px;font-size:13px}\n"
    ".top{display:flex;align-items:baseline;justify-content:space-between;gap:8px}\n"
    ".rank{font-weight:700;font-size:15px}\n"
    ".dist{font-variant-numeric:tabular-nums;color:var(--muted)}\n"
    ".label{display:inline-block;margin-top:6px;padding:1px 8px;border-radius:999px;"
    "background:#e6eef8;color:#234;font-size:12px;font-weight:600}\n"
    ".hit .label{background:#e3f4ea;color:#1c5a3a}.miss .label{background:#fbe6e6;color:#7a1f1f}\n"
    ".path{margin-top:6px;font-family:ui-monospace,'DejaVu Sans Mono',monospace;font-size:11px;"
    "color:var(--muted);white-space:nowrap;overflow:hidden;text-overflow:ellipsis}\n"
    ".note{margin-top:4px;font-size:12px;color:#486581}\n"
    ".queryrow{display:grid;grid-template-columns:260px 1fr;gap:20px;align-items:start}\n"
    "table{border-collapse:collapse;background:var(--card);border-radius:8px;overflow:hidden;"
    "box-shadow:0 1px 3px rgba(15,30,60,.12);font-size:13px}\n"
    "th,td{padding:7px 14px;text-align:right;border-bottom:1px solid var(--line)}\n"
    "th{background:#eef2f7;color:#334e68;font-weight:650}\n"
    "th:first-child,td:first-child{text-align:left}\n"
    "td{font-variant-numeric:tabular-nums}tr:last-child td{border-bottom:none}\n"
    ".figure{background:var(--card);border-radius:10px;padding:12px;display:inline-block;"
    "box-shadow:0 1px 3px rgba(15,30,60,.12)}\n"
    ".figure svg{max-width:100%;height:auto}\n"
    "footer{color:var(--muted);font-size:12px;padding:16px 32px 28px;text-align:center}\n"
    "@media (max-width:700px){.queryrow{grid-template-columns:1fr}}\n";

/* Marks <body data-images> once every picture has loaded (or names the
 * broken ones): lets a headless browser check the page. */
static const char check_script[] =
    "<script>window.addEventListener('load',function(){var im=document.images,bad=0;"
    "for(var i=0;i<im.length;i++)if(!(im[i].complete&&im[i].naturalWidth>0))bad++;"
    "document.body.setAttribute('data-images',bad?('broken '+bad+' of '+im.length):"
    "('ok '+im.length));});</script>\n";

void fct_html_begin(FILE *fp, const char *title, const char *subtitle)
{
    fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
          "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>",
          fp);
    fcti_xml_text(fp, title ? title : "facetdb");
    fprintf(fp, "</title>\n<style>\n%s</style>\n</head>\n<body data-images=\"pending\">\n", css);
    fputs("<header><h1>", fp);
    fcti_xml_text(fp, title ? title : "facetdb");
    fputs("</h1>", fp);
    if (subtitle) {
        fputs("<p>", fp);
        fcti_xml_text(fp, subtitle);
        fputs("</p>", fp);
    }
    fputs("</header>\n<main>\n", fp);
}

void fct_html_heading(FILE *fp, const char *text)
{
    fputs("<h2>", fp);
    fcti_xml_text(fp, text);
    fputs("</h2>\n", fp);
}

static void card(FILE *fp, const fct_html_card *c, const char *cls)
{
    fprintf(fp, "<div class=\"card%s%s\">", cls ? " " : "", cls ? cls : "");
    if (c->png && c->png_len) {
        char *b64 = fct_base64_encode(c->png, c->png_len);
        if (b64) {
            fputs("<img alt=\"", fp);
            fcti_xml_text(fp, c->label ? c->label : "model");
            fprintf(fp, "\" src=\"data:image/png;base64,%s\">", b64);
            free(b64);
        }
    }
    fputs("<div class=\"facts\"><div class=\"top\">", fp);
    if (c->rank > 0) fprintf(fp, "<span class=\"rank\">#%d</span>", c->rank);
    else if (cls && !strcmp(cls, "query")) fputs("<span class=\"rank\">query</span>", fp);
    if (isfinite(c->distance)) fprintf(fp, "<span class=\"dist\">d = %.4g</span>", c->distance);
    fputs("</div>", fp);
    if (c->label) {
        fputs("<span class=\"label\">", fp);
        fcti_xml_text(fp, c->label);
        fputs("</span>", fp);
    }
    if (c->path) {
        fputs("<div class=\"path\" title=\"", fp);
        fcti_xml_text(fp, c->path);
        fputs("\">", fp);
        fcti_xml_text(fp, c->path);
        fputs("</div>", fp);
    }
    if (c->note) {
        fputs("<div class=\"note\">", fp);
        fcti_xml_text(fp, c->note);
        fputs("</div>", fp);
    }
    fputs("</div></div>\n", fp);
}

void fct_html_cards(FILE *fp, const fct_html_card *cards, uint32_t n, const char *highlight_label)
{
    fputs("<div class=\"cards\">\n", fp);
    for (uint32_t i = 0; i < n; i++) {
        const char *cls = NULL;
        if (highlight_label && cards[i].label)
            cls = strcmp(cards[i].label, highlight_label) ? "miss" : "hit";
        card(fp, &cards[i], cls);
    }
    fputs("</div>\n", fp);
}

void fct_html_table(FILE *fp, uint32_t n_cols, const char *const *col_names, uint32_t n_rows,
                    const char *const *cells)
{
    fputs("<table>\n<thead><tr>", fp);
    for (uint32_t c = 0; c < n_cols; c++) {
        fputs("<th>", fp);
        fcti_xml_text(fp, col_names ? col_names[c] : "");
        fputs("</th>", fp);
    }
    fputs("</tr></thead>\n<tbody>\n", fp);
    for (uint32_t r = 0; r < n_rows; r++) {
        fputs("<tr>", fp);
        for (uint32_t c = 0; c < n_cols; c++) {
            fputs("<td>", fp);
            fcti_xml_text(fp, cells ? cells[(size_t)r * n_cols + c] : "");
            fputs("</td>", fp);
        }
        fputs("</tr>\n", fp);
    }
    fputs("</tbody>\n</table>\n", fp);
}

void fct_html_raw(FILE *fp, const char *markup)
{
    if (markup) fputs(markup, fp);
}

int fct_html_end(FILE *fp)
{
    fprintf(fp, "</main>\n<footer>made by facetdb %s</footer>\n%s</body>\n</html>\n",
            FCT_VERSION_STRING, check_script);
    return fcti_stream_status(fp, "the html page");
}

/* The query card beside its results (or alone). */
static void query_row(FILE *fp, const fct_html_card *query, const fct_html_card *results,
                      uint32_t n)
{
    fputs("<div class=\"queryrow\">\n", fp);
    if (query) card(fp, query, "query");
    else fputs("<div></div>\n", fp);
    fct_html_cards(fp, results, n, query ? query->label : NULL);
    fputs("</div>\n", fp);
}

int fct_html_results_write(FILE *fp, const char *title, const fct_html_card *query,
                           const fct_html_card *results, uint32_t n)
{
    if (n && !results) return fct_error_set(FCT_ERR_INVALID, "html: no result cards");
    char sub[1200];
    if (query && query->path) snprintf(sub, sizeof sub, "%u nearest models to %s", n, query->path);
    else snprintf(sub, sizeof sub, "%u nearest models", n);
    fct_html_begin(fp, title ? title : "facetdb query", sub);
    fct_html_heading(fp, "Query and nearest models");
    query_row(fp, query, results, n);
    return fct_html_end(fp);
}

int fct_html_eval_write(FILE *fp, const char *title, uint32_t n_cols, const char *const *col_names,
                        uint32_t n_table_rows, const char *const *cells, const fct_html_row *rows,
                        uint32_t n_rows)
{
    if (n_rows && !rows) return fct_error_set(FCT_ERR_INVALID, "html: no rows");
    /* Checked before the page starts, as results_write checks its cards. */
    for (uint32_t r = 0; r < n_rows; r++)
        if (rows[r].n_results && !rows[r].results)
            return fct_error_set(FCT_ERR_INVALID, "html: row %u has no result cards", r);
    fct_html_begin(fp, title ? title : "facetdb eval", "leave-one-out retrieval by class");
    if (n_cols) {
        fct_html_heading(fp, "Scores per class");
        fct_html_table(fp, n_cols, col_names, n_table_rows, cells);
    }
    for (uint32_t r = 0; r < n_rows; r++) {
        fct_html_heading(fp, rows[r].heading ? rows[r].heading : "query");
        query_row(fp, rows[r].query, rows[r].results, rows[r].n_results);
    }
    return fct_html_end(fp);
}
