/* The pictures of a sweep CSV (outcomes against one varied parameter, or a heat map over two)
 * and of a Monte Carlo CSV (outcome histograms, quarter-turn probabilities). */
#include "tools/plot_internal.h"

#include <math.h>
#include <plplot.h>
#include <stdlib.h>
#include <string.h>

typedef struct outcome_def {
    const char *name;          /* as --outcome takes it */
    const char *base;          /* the column, without its unit word */
    const char *label;
    rs_plot_quantity q;
} outcome_def;

static const outcome_def outcome_defs[] = {
    {"quarter_turns", "quarter_turns", "quarter-turns", RS_PQ_COUNT},
    {"roll_distance", "roll_distance", "roll distance (trip to rest)", RS_PQ_DISTANCE},
    {"travel_distance", "travel_distance", "travel distance (release to rest)", RS_PQ_DISTANCE},
    {"duration", "duration", "duration (trip to rest)", RS_PQ_TIME},
    {"trip_speed", "trip_speed", "trip speed", RS_PQ_SPEED},
    {"average_deceleration", "average_deceleration", "average deceleration", RS_PQ_GS},
    {"peak_roll_rate", "peak_roll_rate", "peak roll rate", RS_PQ_RATE},
    {"impact_count", "impact_count", "impacts", RS_PQ_COUNT},
};
enum { OUTCOME_DEFS = sizeof outcome_defs / sizeof outcome_defs[0] };

static const outcome_def *find_outcome(const char *name)
{
    for (int i = 0; i < OUTCOME_DEFS; i++) {
        const outcome_def *d = &outcome_defs[i];
        size_t n = strlen(d->name);
        /* "roll_distance", or an older file's column name "roll_distance_m". */
        if (strcmp(name, d->name) == 0 || strcmp(name, d->base) == 0 ||
            (strncmp(name, d->name, n) == 0 && name[n] == '_' && strchr(name + n + 1, '_') == NULL))
            return d;
    }
    return NULL;
}

/* One outcome column read for every row, in SI (NAN for a failed run), and in output units. */
typedef struct outcome_column {
    const outcome_def *def;
    double *values;            /* output units */
} outcome_column;

typedef struct batch {
    const rs_plot_table *t;
    const rs_plot_settings *s;
    int rows;                  /* data rows */
    bool *ok;
    int ok_count;
    int varied;                /* sweep: columns before status */
    char varied_label[2][160];
    double *x[2];              /* sweep: the varied values, as typed */
    outcome_column outcomes[4];
    int outcome_count;
} batch;

static void free_batch(batch *b)
{
    free(b->ok);
    for (int v = 0; v < 2; v++) free(b->x[v]);
    for (int k = 0; k < b->outcome_count; k++) free(b->outcomes[k].values);
}

static int read_outcome(batch *b, const outcome_def *d, FILE *err)
{
    outcome_column *c = &b->outcomes[b->outcome_count];
    c->def = d;
    c->values = malloc(((size_t)b->rows + 1) * sizeof *c->values);
    if (!c->values) {
        fprintf(err, "rollsim plot: out of memory\n");
        return -1;
    }
    b->outcome_count++;
    char message[4400];
    if (rs_plot_table_numbers(b->t, d->base, d->q, true, c->values, message,
                              sizeof message) != 0) {
        fprintf(err, "rollsim plot: %s\n", message);
        return -1;
    }
    for (int r = 0; r < b->rows; r++) {
        if (!b->ok[r]) c->values[r] = NAN;
        else if (!isfinite(c->values[r])) {
            fprintf(err, "rollsim plot: %s: line %d: an ok run without its %s\n", b->t->path,
                    rs_plot_table_line(b->t, r + 1), d->base);
            return -1;
        }
        c->values[r] = rs_plot_value(c->values[r], d->q, b->s->units);
    }
    return 0;
}

/* Status of every row, and the outcomes wanted (names NULL-terminated). */
static int read_batch(const rs_plot_table *t, const rs_plot_settings *s,
                      const char *const *names, batch *b, FILE *err)
{
    memset(b, 0, sizeof *b);
    b->t = t;
    b->s = s;
    b->rows = t->rows - 1;
    if (b->rows < 1) {
        fprintf(err, "rollsim plot: %s: a header and no runs\n", t->path);
        return -1;
    }
    int status = rs_plot_table_column(t, "status");
    b->ok = calloc((size_t)b->rows, sizeof *b->ok);
    if (!b->ok) {
        fprintf(err, "rollsim plot: out of memory\n");
        return -1;
    }
    for (int r = 0; r < b->rows; r++) {
        const char *text = rs_plot_table_text(t, r + 1, status);
        b->ok[r] = text && strcmp(text, "ok") == 0;
        b->ok_count += b->ok[r];
        if (!text || (!b->ok[r] && strcmp(text, "failed") != 0)) {
            fprintf(err, "rollsim plot: %s: line %d: status '%s', expected ok or failed\n",
                    t->path, rs_plot_table_line(t, r + 1), text ? text : "");
            return -1;
        }
    }
    for (const char *const *n = names; *n; n++) {
        const outcome_def *d = find_outcome(*n);
        if (!d) {
            fprintf(err, "rollsim plot: --outcome %s: not one of quarter_turns, roll_distance, "
                         "travel_distance, duration, trip_speed, average_deceleration, "
                         "peak_roll_rate, impact_count\n", *n);
            return -1;
        }
        if (read_outcome(b, d, err) != 0) return -1;
    }
    return 0;
}

static const char *const default_outcomes[] = {"quarter_turns", "roll_distance", "duration",
                                               "peak_roll_rate", NULL};

/* Keys whose values have no unit: friction, restitution, impulse ratios, fractions. */
static bool dimensionless_key(const char *key)
{
    const char *leaf = strrchr(key, '.');
    leaf = leaf ? leaf + 1 : key;
    static const char *const words[] = {"friction", "restitution", "ratio", "fraction", "factor"};
    for (size_t i = 0; i < sizeof words / sizeof words[0]; i++)
        if (strstr(leaf, words[i])) return true;
    return strcmp(leaf, "e") == 0 || strcmp(leaf, "mu") == 0;
}

/* "launch.speed" over "mph" (or an older file's "launch.speed[mph]") -> "launch.speed [mph]";
 * a dimensionless key as it is; another key swept in bare numbers, which rollsim reads as SI,
 * "vehicle.template.track [SI]". */
void rs_plot_varied_label(const char *header, const char *unit, char *out, size_t size)
{
    const char *open = strchr(header, '[');
    if (unit && strcmp(unit, "1") != 0) snprintf(out, size, "%s [%s]", header, unit);
    else if (open && open != header) snprintf(out, size, "%.*s %s", (int)(open - header), header, open);
    else if (dimensionless_key(header)) snprintf(out, size, "%s", header);
    else snprintf(out, size, "%s [SI]", header);
}

static double title_lines(const char *first, const char *second, const rs_plot_page *page)
{
    return rs_plot_heading(page, first, second, NULL);
}

static const char *base_name(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

/* ---- a sweep over one parameter ---------------------------------------------------------- */

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void draw_outcomes(const void *data, const rs_plot_page *full)
{
    const batch *b = data;
    rs_plot_page smaller = *full, *page = &smaller;
    if (b->outcome_count > 1) smaller.text *= 0.8;
    plschr(0.0, page->text);
    char first[512], second[256];
    snprintf(first, sizeof first, "Sweep: outcomes against %s", b->varied_label[0]);
    snprintf(second, sizeof second, "%.200s: %d run%s, %d failed", base_name(b->t->path), b->rows,
             b->rows == 1 ? "" : "s",
             b->rows - b->ok_count);
    double heading = title_lines(first, second, page);
    int n = b->outcome_count, cols = n > 1 ? 2 : 1, rows = (n + cols - 1) / cols;
    double xlo, xhi;
    rs_plot_range(b->x[0], b->rows, 0.04, false, &xlo, &xhi);
    /* The runs in order of the varied value, for the lines. */
    int *order = malloc((size_t)b->rows * sizeof *order);
    double *pairs = malloc(2 * (size_t)b->rows * sizeof *pairs);
    double *lx = malloc((size_t)b->rows * sizeof *lx), *ly = malloc((size_t)b->rows * sizeof *ly);
    if (!order || !pairs || !lx || !ly) {
        free(order);
        free(pairs);
        free(lx);
        free(ly);
        return;
    }
    for (int r = 0; r < b->rows; r++) {
        pairs[2 * r] = b->x[0][r];
        pairs[2 * r + 1] = r;
    }
    qsort(pairs, (size_t)b->rows, 2 * sizeof *pairs, compare_doubles);
    for (int r = 0; r < b->rows; r++) order[r] = (int)pairs[2 * r + 1];
    double left = fmax(0.095, rs_plot_chars_x(page, 6.6)), right = 0.985;
    double top = 1.0 - heading - 0.02, bottom = rs_plot_chars_y(page, 4.4);
    double hgap = fmax(0.1, rs_plot_chars_x(page, 7.4)), vgap = rs_plot_chars_y(page, 5.2);
    double w = (right - left - hgap * (cols - 1)) / cols, h = (top - bottom - vgap * (rows - 1)) / rows;
    for (int k = 0; k < n; k++) {
        const outcome_column *c = &b->outcomes[k];
        int r = k / cols, col = k % cols;
        double x0 = left + col * (w + hgap), y1 = top - r * (h + vgap);
        double lo, hi;
        rs_plot_range(c->values, b->rows, 0.08, c->def->q == RS_PQ_COUNT, &lo, &hi);
        int failed = 0;
        for (int i = 0; i < b->rows; i++) failed += !b->ok[i];
        if (failed) hi += 0.4 * (hi - lo);   /* room for the legend */
        plvpor(x0, x0 + w, y1 - h, y1);
        plwind(xlo, xhi, lo, hi);
        double ytick = rs_plot_nice_step(lo, hi, 6);
        if (c->def->q == RS_PQ_COUNT) ytick = fmax(1.0, round(ytick));
        char label[160];
        rs_plot_label(label, sizeof label, c->def->label, c->def->q, b->s->units);
        rs_plot_frame(b->varied_label[0], label, true, rs_plot_nice_step(xlo, xhi, 6), ytick);
        int m = 0;
        for (int i = 0; i < b->rows; i++)
            if (b->ok[order[i]]) {
                lx[m] = b->x[0][order[i]];
                ly[m++] = c->values[order[i]];
            }
        if (c->def->q == RS_PQ_COUNT) {
            /* Counts change in steps: hold each value to halfway to the next run. */
            for (int i = 0; i < m; i++) {
                double a = i > 0 ? 0.5 * (lx[i - 1] + lx[i]) : lx[i];
                double z = i + 1 < m ? 0.5 * (lx[i] + lx[i + 1]) : lx[i];
                double sx[2] = {a, z}, sy[2] = {ly[i], ly[i]};
                rs_plot_line(2, sx, sy, RS_COL_BLUE, 2.0, 1);
                if (i + 1 < m) {
                    double vx[2] = {z, z}, vy[2] = {ly[i], ly[i + 1]};
                    rs_plot_line(2, vx, vy, RS_COL_BLUE, 1.0, 1);
                }
            }
        } else {
            rs_plot_line(m, lx, ly, RS_COL_BLUE, 2.0, 1);
        }
        plcol0(RS_COL_BLUE);
        plpoin(m, lx, ly, 17);
        double fy = lo + 0.04 * (hi - lo);
        for (int i = 0; i < b->rows; i++)
            if (!b->ok[i]) {
                plcol0(RS_COL_RED);
                plpoin(1, &b->x[0][i], &fy, 5);
            }
        if (failed) {
            char note[64];
            snprintf(note, sizeof note, "%d failed run%s (at the bottom)", failed,
                     failed == 1 ? "" : "s");
            const char *text[] = {c->def->label, note};
            int colors[] = {RS_COL_BLUE, RS_COL_RED}, styles[] = {1, 0};
            rs_plot_legend(2, text, colors, styles, NULL, false, 0.65);
        }
    }
    free(order);
    free(pairs);
    free(lx);
    free(ly);
}

/* ---- a sweep over two parameters: the heat map ------------------------------------------- */

/* The distinct values of v, sorted; their count. */
static int distinct(const double *v, int n, double *out)
{
    memcpy(out, v, (size_t)n * sizeof *out);
    qsort(out, (size_t)n, sizeof *out, compare_doubles);
    int m = 0;
    for (int i = 0; i < n; i++)
        if (m == 0 || out[i] != out[m - 1]) out[m++] = out[i];
    return m;
}

/* Cell edges halfway between the values (the outer ones as far out). */
static void edges(const double *v, int m, double *e)
{
    for (int i = 1; i < m; i++) e[i] = 0.5 * (v[i - 1] + v[i]);
    double first = m > 1 ? v[1] - v[0] : fmax(1.0, fabs(v[0]) * 0.1);
    double last = m > 1 ? v[m - 1] - v[m - 2] : first;
    e[0] = v[0] - 0.5 * first;
    e[m] = v[m - 1] + 0.5 * last;
}

static int index_of(const double *v, int m, double x)
{
    for (int i = 0; i < m; i++)
        if (v[i] == x) return i;
    return -1;
}

/* A perceptually even colour map from dark blue through green to yellow (viridis' ends). */
static void set_colour_map(void)
{
    PLFLT at[5] = {0.0, 0.25, 0.5, 0.75, 1.0};
    PLFLT r[5] = {0.267, 0.231, 0.129, 0.369, 0.992};
    PLFLT g[5] = {0.005, 0.322, 0.569, 0.788, 0.906};
    PLFLT bl[5] = {0.329, 0.545, 0.553, 0.384, 0.145};
    plscmap1n(256);
    plscmap1l(1, 5, at, r, g, bl, NULL);
}

static bool bright(double f)
{
    return f > 0.55;   /* the upper part of the map is light: dark text there */
}

static void draw_heatmap(const void *data, const rs_plot_page *page)
{
    const batch *b = data;
    const outcome_column *c = &b->outcomes[0];
    char first[512], second[512], label[160];
    rs_plot_label(label, sizeof label, c->def->label, c->def->q, b->s->units);
    snprintf(first, sizeof first, "Sweep: %s over %s and %s", c->def->label,
             b->varied_label[0], b->varied_label[1]);
    snprintf(second, sizeof second, "%.200s: %d run%s, %d failed", base_name(b->t->path), b->rows,
             b->rows == 1 ? "" : "s",
             b->rows - b->ok_count);
    double heading = title_lines(first, second, page);
    double *xs = malloc((size_t)b->rows * sizeof *xs), *ys = malloc((size_t)b->rows * sizeof *ys);
    double *xe = malloc(((size_t)b->rows + 1) * sizeof *xe);
    double *ye = malloc(((size_t)b->rows + 1) * sizeof *ye);
    if (!xs || !ys || !xe || !ye) {
        free(xs);
        free(ys);
        free(xe);
        free(ye);
        return;
    }
    int nx = distinct(b->x[0], b->rows, xs), ny = distinct(b->x[1], b->rows, ys);
    edges(xs, nx, xe);
    edges(ys, ny, ye);
    double lo, hi;
    rs_plot_range(c->values, b->rows, 0.0, false, &lo, &hi);
    bool discrete = c->def->q == RS_PQ_COUNT;
    if (discrete) {
        lo = floor(lo + 1e-9) - 0.5;
        hi = ceil(hi - 1e-9) + 0.5;
    }
    set_colour_map();
    double top = 1.0 - heading - 0.02;
    double bottom = rs_plot_chars_y(page, 4.4), left = fmax(0.1, rs_plot_chars_x(page, 6.6));
    plvpor(left, 0.84, bottom, top);
    plwind(xe[0], xe[nx], ye[0], ye[ny]);
    double cell_px = fmin(0.74 * page->width / nx, 0.79 * page->height / ny);
    for (int r = 0; r < b->rows; r++) {
        int i = index_of(xs, nx, b->x[0][r]), j = index_of(ys, ny, b->x[1][r]);
        double px[4] = {xe[i], xe[i + 1], xe[i + 1], xe[i]}, py[4] = {ye[j], ye[j], ye[j + 1], ye[j + 1]};
        double f = b->ok[r] ? (c->values[r] - lo) / (hi - lo) : 0.0;
        if (b->ok[r]) plcol1(fmax(0.0, fmin(1.0, f)));
        else plcol0(RS_COL_LIGHT);
        plfill(4, px, py);
        if (cell_px > 34.0) {
            char text[32];
            if (!b->ok[r]) snprintf(text, sizeof text, "failed");
            else if (discrete) snprintf(text, sizeof text, "%.0f", c->values[r]);
            else snprintf(text, sizeof text, "%.3g", c->values[r]);
            plschr(0.0, page->text * fmin(0.9, cell_px / 70.0));
            plcol0(!b->ok[r] || bright(f) ? RS_COL_INK : RS_COL_BACKGROUND);
            double mid = 0.5 * (ye[j] + ye[j + 1]), shift = 0.0;
            plptex(0.5 * (xe[i] + xe[i + 1]), mid + shift, 1.0, 0.0, 0.5, text);
            plschr(0.0, page->text);
        }
    }
    plcol0(RS_COL_INK);
    /* Ticks at the swept values when they are few, else evenly. */
    plbox("bc", 0, 0, "bc", 0, 0);
    if (nx <= 12) {
        for (int i = 0; i < nx; i++) {
            char text[32];
            snprintf(text, sizeof text, "%g", xs[i]);
            plmtex("b", 1.4, (xs[i] - xe[0]) / (xe[nx] - xe[0]), 0.5, text);
        }
    } else {
        plbox("nst", rs_plot_nice_step(xe[0], xe[nx], 8), 0, "", 0, 0);
    }
    if (ny <= 12) {
        for (int j = 0; j < ny; j++) {
            char text[32];
            snprintf(text, sizeof text, "%g", ys[j]);
            plmtex("lv", 0.8, (ys[j] - ye[0]) / (ye[ny] - ye[0]), 1.0, text);
        }
    } else {
        plbox("", 0, 0, "nstv", rs_plot_nice_step(ye[0], ye[ny], 8), 0);
    }
    plmtex("b", 3.0, 0.5, 0.5, b->varied_label[0]);
    plmtex("l", 5.2, 0.5, 0.5, b->varied_label[1]);

    /* The colour bar. */
    plvpor(0.875, 0.905, bottom, top);
    plwind(0.0, 1.0, lo, hi);
    int steps = discrete ? (int)lround(hi - lo) : 64;
    for (int k = 0; k < steps; k++) {
        double a = lo + (hi - lo) * k / steps, z = lo + (hi - lo) * (k + 1) / steps;
        double px[4] = {0.0, 1.0, 1.0, 0.0}, py[4] = {a, a, z, z};
        plcol1((k + 0.5) / steps);
        plfill(4, px, py);
    }
    plcol0(RS_COL_INK);
    double tick = rs_plot_nice_step(lo, hi, 8);
    if (discrete) tick = fmax(1.0, round(tick));
    if (discrete) {
        plbox("bc", 0, 0, "bc", 0, 0);
        for (double q = ceil((lo + 0.5) / tick) * tick; q < hi; q += tick) {
            char text[16];
            snprintf(text, sizeof text, "%.0f", q);
            plmtex("rv", 0.6, (q - lo) / (hi - lo), 0.0, text);
        }
    } else {
        plbox("bc", 0, 0, "bcmstv", tick, 0);
    }
    plmtex("r", discrete ? 3.0 : 5.0, 0.5, 0.5, label);
    free(xs);
    free(ys);
    free(xe);
    free(ye);
}

int rs_plot_sweep(const rs_plot_table *t, const rs_plot_settings *s, FILE *err)
{
    int varied = rs_plot_table_column(t, "status");
    if (varied < 1 || varied > 2) {
        fprintf(err, "rollsim plot: %s: a sweep over %d parameters: plot sweeps over one or "
                     "two\n", t->path, varied);
        return -1;
    }
    const char *one[] = {s->outcome ? s->outcome : "quarter_turns", NULL};
    const char *const *names = varied == 2 || s->outcome ? one : default_outcomes;
    batch b;
    int status = read_batch(t, s, names, &b, err);
    b.varied = varied;
    for (int v = 0; status == 0 && v < varied; v++) {
        rs_plot_varied_label(t->cells[0][v], v < t->units_width ? t->units[v] : NULL,
                             b.varied_label[v], sizeof b.varied_label[v]);
        b.x[v] = malloc((size_t)b.rows * sizeof *b.x[v]);
        char message[4400];
        if (!b.x[v]) {
            fprintf(err, "rollsim plot: out of memory\n");
            status = -1;
        } else if (rs_plot_table_numbers(t, t->cells[0][v], RS_PQ_NONE, false, b.x[v], message,
                                         sizeof message) != 0) {
            fprintf(err, "rollsim plot: %s\n", message);
            status = -1;
        }
    }
    if (status == 0 && b.ok_count == 0) {
        fprintf(err, "rollsim plot: %s: every run failed: nothing to draw\n", t->path);
        status = -1;
    }
    if (status == 0)
        status = varied == 1 ? rs_plot_figure(s, "outcomes", 1400, 1000, draw_outcomes, &b, err)
                             : rs_plot_figure(s, "heatmap", 1200, 900, draw_heatmap, &b, err);
    free_batch(&b);
    return status;
}

/* ---- Monte Carlo ------------------------------------------------------------------------- */

/* The q-quantile of sorted values (linear between order statistics). */
static double quantile(const double *sorted, int n, double q)
{
    double at = q * (n - 1);
    int i = (int)floor(at);
    if (i >= n - 1) return sorted[n - 1];
    return sorted[i] + (at - i) * (sorted[i + 1] - sorted[i]);
}

static void draw_histograms(const void *data, const rs_plot_page *full)
{
    const batch *b = data;
    rs_plot_page smaller = *full, *page = &smaller;
    smaller.text *= 0.8;
    plschr(0.0, page->text);
    char first[256], second[512];
    snprintf(first, sizeof first, "Monte Carlo: the outcomes of %d sample%s", b->rows,
             b->rows == 1 ? "" : "s");
    snprintf(second, sizeof second, "%.200s: %d ran, %d failed", base_name(b->t->path), b->ok_count,
             b->rows - b->ok_count);
    double heading = title_lines(first, second, page);
    double *sorted = malloc((size_t)b->rows * sizeof *sorted);
    if (!sorted) return;
    double left = fmax(0.095, rs_plot_chars_x(page, 6.6)), right = 0.985;
    double top = 1.0 - heading - 0.02, bottom = rs_plot_chars_y(page, 4.4);
    double hgap = fmax(0.1, rs_plot_chars_x(page, 7.4)), vgap = rs_plot_chars_y(page, 5.2);
    double w = (right - left - hgap) / 2, h = (top - bottom - vgap) / 2;
    for (int k = 0; k < b->outcome_count; k++) {
        const outcome_column *c = &b->outcomes[k];
        int n = 0;
        for (int r = 0; r < b->rows; r++)
            if (b->ok[r]) sorted[n++] = c->values[r];
        qsort(sorted, (size_t)n, sizeof *sorted, compare_doubles);
        int bins = (int)ceil(sqrt((double)n));
        bins = bins < 5 ? 5 : bins > 40 ? 40 : bins;
        double lo = sorted[0], hi = sorted[n - 1];
        if (!(hi > lo)) {
            double widen = fabs(lo) > 0.0 ? 0.05 * fabs(lo) : 0.5;
            lo -= widen;
            hi += widen;
        }
        double width = (hi - lo) / bins;
        int counts[40] = {0}, most = 1;
        for (int i = 0; i < n; i++) {
            int bin = (int)((sorted[i] - lo) / width);
            if (bin >= bins) bin = bins - 1;
            if (bin < 0) bin = 0;
            counts[bin]++;
        }
        for (int i = 0; i < bins; i++) most = counts[i] > most ? counts[i] : most;
        int r = k / 2, col = k % 2;
        double x0 = left + col * (w + hgap), y1 = top - r * (h + vgap);
        double pad = 0.04 * (hi - lo), ytop = most * 1.6;
        plvpor(x0, x0 + w, y1 - h, y1);
        plwind(lo - pad, hi + pad, 0.0, ytop);
        char label[160];
        rs_plot_label(label, sizeof label, c->def->label, c->def->q, b->s->units);
        double ytick = fmax(1.0, round(rs_plot_nice_step(0.0, ytop, 5)));
        rs_plot_frame(label, "samples per bin", true, rs_plot_nice_step(lo, hi, 6), ytick);
        for (int i = 0; i < bins; i++) {
            if (!counts[i]) continue;
            double a = lo + i * width, z = a + width;
            double px[5] = {a, z, z, a, a}, py[5] = {0.0, 0.0, counts[i], counts[i], 0.0};
            plcol0(RS_COL_HOOD);
            plfill(4, px, py);
            rs_plot_line(5, px, py, RS_COL_BODY, 1.0, 1);
        }
        double marks[3] = {quantile(sorted, n, 0.05), quantile(sorted, n, 0.5),
                           quantile(sorted, n, 0.95)};
        for (int m = 0; m < 3; m++) {
            double mx[2] = {marks[m], marks[m]}, my[2] = {0.0, ytop};
            rs_plot_line(2, mx, my, m == 1 ? RS_COL_RED : RS_COL_ORANGE, 2.0, m == 1 ? 1 : 2);
        }
        char median[96], spread[128], bins_text[64];
        const char *unit = rs_plot_unit(c->def->q, b->s->units);
        snprintf(median, sizeof median, "median %.3g %s", marks[1], unit);
        snprintf(spread, sizeof spread, "5 %% and 95 %%: %.3g and %.3g %s", marks[0], marks[2],
                 unit);
        snprintf(bins_text, sizeof bins_text, "%d samples in %d bins", n, bins);
        const char *text[] = {bins_text, median, spread};
        int colors[] = {RS_COL_HOOD, RS_COL_RED, RS_COL_ORANGE}, styles[] = {1, 1, 2};
        bool box[] = {true, false, false};
        rs_plot_legend(3, text, colors, styles, box, marks[1] < 0.5 * (lo + hi), 0.65);
    }
    free(sorted);
}

static void draw_quarter_turns(const void *data, const rs_plot_page *page)
{
    const batch *b = data;
    const outcome_column *c = &b->outcomes[0];
    char first[256], second[512];
    snprintf(first, sizeof first, "Monte Carlo: probability of each quarter-turn count");
    snprintf(second, sizeof second, "%.200s: %d sample%s, %d ran, %d failed", base_name(b->t->path),
             b->rows, b->rows == 1 ? "" : "s", b->ok_count, b->rows - b->ok_count);
    double heading = title_lines(first, second, page);
    int max = 0;
    for (int r = 0; r < b->rows; r++)
        if (b->ok[r] && c->values[r] > max) max = (int)lround(c->values[r]);
    int *counts = calloc((size_t)max + 1, sizeof *counts);
    if (!counts) return;
    for (int r = 0; r < b->rows; r++)
        if (b->ok[r]) counts[(int)lround(fmax(0.0, c->values[r]))]++;
    double most = 0.0;
    for (int q = 0; q <= max; q++) most = fmax(most, 100.0 * counts[q] / b->ok_count);
    double ytop = fmin(100.0, most * 1.2 + 2.0);
    if (most * 1.12 > ytop) ytop = most * 1.12;
    double x0 = fmax(0.1, rs_plot_chars_x(page, 6.6)), x1 = 0.97;
    plvpor(x0, x1, rs_plot_chars_y(page, 4.4), 1.0 - heading - 0.03);
    plwind(-0.6, max + 0.6, 0.0, ytop);
    double xtick = fmax(1.0, round(rs_plot_nice_step(0.0, max, 16)));
    rs_plot_frame("quarter-turns (whole quarter-turns of accumulated roll, trip to rest)",
                  "probability [%]", true, xtick, rs_plot_nice_step(0.0, ytop, 6));
    /* The percentages in one size that fits over the bars. */
    bool many = max + 1 > 12;
    double bar = 0.95 * (x1 - x0) / (max + 1.2), size = page->text * 0.8;
    for (int q = 0; q <= max; q++) {
        char text[32];
        snprintf(text, sizeof text, many ? "%.1f" : "%.1f %%", 100.0 * counts[q] / b->ok_count);
        if (counts[q]) size = rs_plot_fit(text, bar, size, page);
    }
    plschr(0.0, size);
    for (int q = 0; q <= max; q++) {
        if (!counts[q]) continue;
        double p = 100.0 * counts[q] / b->ok_count;
        double px[5] = {q - 0.38, q + 0.38, q + 0.38, q - 0.38, q - 0.38};
        double py[5] = {0.0, 0.0, p, p, 0.0};
        plcol0(RS_COL_BODY);
        plfill(4, px, py);
        rs_plot_line(5, px, py, RS_COL_ROOF, 1.0, 1);
        char text[32];
        snprintf(text, sizeof text, many ? "%.1f" : "%.1f %%", p);
        plcol0(RS_COL_INK);
        plptex(q, p + 0.015 * ytop, 1.0, 0.0, 0.5, text);
    }
    plschr(0.0, page->text);
    free(counts);
}

static const char *const montecarlo_outcomes[] = {"roll_distance", "duration",
                                                  "average_deceleration", "peak_roll_rate",
                                                  NULL};

int rs_plot_montecarlo(const rs_plot_table *t, const rs_plot_settings *s, FILE *err)
{
    /* Both read before either picture is drawn, so that a missing column draws nothing. */
    batch quarter_turns, outcomes;
    static const char *const quarter[] = {"quarter_turns", NULL};
    int status = read_batch(t, s, quarter, &quarter_turns, err);
    if (status == 0) {
        status = read_batch(t, s, montecarlo_outcomes, &outcomes, err);
        if (status == 0 && outcomes.ok_count == 0) {
            fprintf(err, "rollsim plot: %s: every sample failed: nothing to draw\n", t->path);
            status = -1;
        }
        if (status == 0)
            status = rs_plot_figure(s, "quarter-turns", 1000, 700, draw_quarter_turns,
                                    &quarter_turns, err);
        if (status == 0)
            status = rs_plot_figure(s, "histograms", 1400, 1000, draw_histograms, &outcomes, err);
        free_batch(&outcomes);
    }
    free_batch(&quarter_turns);
    return status;
}
