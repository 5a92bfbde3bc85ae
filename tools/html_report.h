/* The report of a run as one self-contained HTML page (rollsim report): identity, vehicle and
 * ground, outcome, impact table, plan view, the figures of rollsim plot inlined as SVG, and the
 * rollover playing in 3-D (the glTF of rollsim export, base64, with three.js inlined). Nothing
 * is fetched when the page is viewed. tools/cmd_report.c gathers the pieces; this writes them. */
#ifndef ROLLSIM_TOOLS_HTML_REPORT_H
#define ROLLSIM_TOOLS_HTML_REPORT_H

#include <cjson/cJSON.h>
#include <stddef.h>
#include <stdio.h>

#include "tools/plot_internal.h"

/* One figure of rollsim plot, as the SVG text PLplot wrote. */
typedef struct rs_report_figure {
    const char *name;          /* "histories" */
    const char *caption;
    char *svg;                 /* the file's text; NULL: not drawn (caption says why) */
} rs_report_figure;

#define RS_REPORT_MAX_FIGURES 4
#define RS_REPORT_IMPACT_COLUMNS 16   /* the numbers of impacts.csv the table shows */

typedef struct rs_report_inputs {
    const char *run_dir;
    const cJSON *summary;               /* summary.json */
    const rs_plot_run *run;             /* trajectory, impacts; geometry NULL when unknown */
    const rs_plot_table *impacts;       /* impacts.csv as written */
    const double *impact_numbers;       /* its numbers in SI: column c of impact i at
                                         * c * impact count + i (rs_report_impact_numbers) */
    const char *geometry_note;          /* why the vehicle is unknown, or NULL */
    const struct rs_robustness_summary *robustness;   /* robustness.json, or NULL: no panel */
    rs_unit_system units;
    rs_report_figure figures[RS_REPORT_MAX_FIGURES];
    int figure_count;
    const unsigned char *glb;           /* rollover.glb; NULL: no 3-D view, glb_note says why */
    const char *glb_note;
    size_t glb_size;
    const char *three_js, *gltf_loader_js, *orbit_controls_js;   /* script texts */
} rs_report_inputs;

/* Reads the numbers the impact table shows from impacts.csv into values (room for
 * RS_REPORT_IMPACT_COLUMNS times its rows), in SI. 0, or -1 with err naming the file and the
 * column that is missing or not a number. */
int rs_report_impact_numbers(const rs_plot_table *table, double *values, char *err,
                             size_t errlen);

/* Writes the page. 0, or -1 when a write failed (the caller removes the file). */
int rs_report_write_html(FILE *out, const rs_report_inputs *in);

/* text with & < > " ' as entities. */
void rs_html_put_text(FILE *out, const char *text);

/* An SVG document inlined as an <svg> element: what comes before <svg is dropped, and every
 * id and reference to one (id="x", href="#x", url(#x)) gets `prefix`, so that figures drawn
 * with the same glyph ids do not take each other's glyphs. */
void rs_html_put_svg(FILE *out, const char *svg, const char *prefix);

/* A script's text inside <script>: "</script" and "<!--" written as "\x3C/script" and "\x3C!--"
 * (the same inside JavaScript strings, regular expressions and comments), so that the HTML
 * parser does not end the element early. */
void rs_html_put_script(FILE *out, const char *js);

/* Bytes as base64 (RFC 4648), 76 characters a line. */
void rs_html_put_base64(FILE *out, const unsigned char *bytes, size_t size);

#endif
