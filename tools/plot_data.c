/* The data rollsim plot draws: quantities in the output units, CSV files read with libcsv, and
 * the files of a run directory. */
#include "tools/plot_internal.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "sim/base/domain.h"
#include "sim/base/input_file.h"
#include "tools/csv_cells.h"
#include "tools/run_output.h"

#define FOOT 0.3048
#define MILE_PER_HOUR 0.44704
#define POUND_FORCE 4.4482216152605
#define FOOT_POUND (FOOT * POUND_FORCE)

/* ---- quantities -------------------------------------------------------------------------- */

double rs_plot_value(double si, rs_plot_quantity q, rs_unit_system units)
{
    bool us = units == RS_UNITS_US;
    switch (q) {
    case RS_PQ_DISTANCE: return us ? si / FOOT : si;
    case RS_PQ_SPEED: return us ? si / MILE_PER_HOUR : si;
    case RS_PQ_ANGLE:
    case RS_PQ_RATE: return si * 180.0 / M_PI;
    case RS_PQ_ENERGY: return us ? si / FOOT_POUND / 1000.0 : si / 1000.0;
    case RS_PQ_IMPULSE: return us ? si / POUND_FORCE : si / 1000.0;
    default: return si;
    }
}

const char *rs_plot_unit(rs_plot_quantity q, rs_unit_system units)
{
    bool us = units == RS_UNITS_US;
    switch (q) {
    case RS_PQ_DISTANCE: return us ? "ft" : "m";
    case RS_PQ_SPEED: return us ? "mph" : "m/s";
    case RS_PQ_TIME: return "s";
    case RS_PQ_ANGLE: return "deg";
    case RS_PQ_RATE: return "deg/s";
    case RS_PQ_ENERGY: return us ? "10³ ft·lb" : "kJ";
    case RS_PQ_IMPULSE: return us ? "lbf·s" : "kN·s";
    case RS_PQ_GS: return "g";
    default: return "";
    }
}

void rs_plot_label(char *out, size_t size, const char *name, rs_plot_quantity q,
                   rs_unit_system units)
{
    const char *unit = rs_plot_unit(q, units);
    if (unit[0]) snprintf(out, size, "%s [%s]", name, unit);
    else snprintf(out, size, "%s", name);
}

/* ---- CSV --------------------------------------------------------------------------------- */

/* The table's cells as tools/csv_cells.c holds them (the same arrays, not a copy). */
static rs_csv_cells table_cells(const rs_plot_table *t)
{
    return (rs_csv_cells){.cells = t->cells, .widths = t->widths, .rows = t->rows,
                          .units = t->units, .units_width = t->units_width};
}

int rs_plot_table_read(const char *path, rs_plot_table *t, char *err, size_t errlen)
{
    memset(t, 0, sizeof *t);
    snprintf(t->path, sizeof t->path, "%s", path);
    struct stat st;
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) {
        snprintf(err, errlen, "%s: is a directory, expected a CSV file", path);
        return -1;
    }
    rs_csv_cells cells;
    if (rs_csv_read(path, &cells, err, errlen) != 0) return -1;
    if (cells.rows == 0) {
        snprintf(err, errlen, "%s: empty file, expected a CSV header line", path);
        rs_csv_free(&cells);
        return -1;
    }
    t->cells = cells.cells;
    t->widths = cells.widths;
    t->rows = cells.rows;
    t->units = cells.units;
    t->units_width = cells.units_width;
    return 0;
}

void rs_plot_table_free(rs_plot_table *t)
{
    rs_csv_cells cells = table_cells(t);
    rs_csv_free(&cells);
    t->cells = NULL;
    t->widths = NULL;
    t->rows = 0;
    t->units = NULL;
    t->units_width = 0;
}

int rs_plot_table_column(const rs_plot_table *t, const char *name)
{
    rs_csv_cells cells = table_cells(t);
    return rs_csv_column(&cells, name);
}

int rs_plot_table_line(const rs_plot_table *t, int row)
{
    rs_csv_cells cells = table_cells(t);
    return rs_csv_line(&cells, row);
}

const char *rs_plot_table_text(const rs_plot_table *t, int row, int column)
{
    rs_csv_cells cells = table_cells(t);
    return rs_csv_text(&cells, row, column);
}

/* The column of a quantity (tools/csv_cells.c reads its unit), its scale to SI (to g for
 * RS_PQ_GS). */
static int unit_column(const rs_plot_table *t, const char *base, rs_plot_quantity q,
                       double *scale)
{
    static const rs_dimension dimensions[] = {
        [RS_PQ_DISTANCE] = RS_DIM_LENGTH, [RS_PQ_SPEED] = RS_DIM_SPEED,
        [RS_PQ_TIME] = RS_DIM_TIME,       [RS_PQ_ANGLE] = RS_DIM_ANGLE,
        [RS_PQ_RATE] = RS_DIM_ANGULAR_RATE, [RS_PQ_ENERGY] = RS_DIM_ENERGY,
        [RS_PQ_GS] = RS_DIM_ACCELERATION};
    rs_csv_cells cells = table_cells(t);
    *scale = 1.0;
    if (q == RS_PQ_IMPULSE) return rs_csv_impulse_column(&cells, base, scale);
    if (q == RS_PQ_NONE || q == RS_PQ_COUNT) return rs_csv_column(&cells, base);
    int c = rs_csv_unit_column(&cells, base, dimensions[q], scale);
    if (q == RS_PQ_GS) *scale /= RS_STANDARD_GRAVITY;
    return c;
}

static const char *unit_examples(rs_plot_quantity q)
{
    switch (q) {
    case RS_PQ_DISTANCE: return "m or ft";
    case RS_PQ_SPEED: return "m/s or mph";
    case RS_PQ_TIME: return "s";
    case RS_PQ_ANGLE: return "deg";
    case RS_PQ_RATE: return "deg/s";
    case RS_PQ_IMPULSE: return "N s or lbf s";
    case RS_PQ_ENERGY: return "J or ft-lb";
    case RS_PQ_GS: return "g";
    default: return "";
    }
}

int rs_plot_table_numbers(const rs_plot_table *t, const char *base, rs_plot_quantity q,
                          bool optional_cells, double *values, char *err, size_t errlen)
{
    double scale;
    int c = unit_column(t, base, q, &scale);
    if (c < 0) {
        const char *unit = unit_examples(q);
        if (unit[0])
            snprintf(err, errlen, "%s: line 1: no column '%s' with its unit (%s) in the units "
                     "row", t->path, base, unit);
        else
            snprintf(err, errlen, "%s: line 1: no column '%s'", t->path, base);
        return -1;
    }
    for (int r = 1; r < t->rows; r++) {
        const char *text = rs_plot_table_text(t, r, c);
        if (!text && optional_cells) {
            values[r - 1] = NAN;
            continue;
        }
        char *end = NULL;
        double v = text ? strtod(text, &end) : NAN;
        if (!text || end == text || *end != '\0' || !isfinite(v)) {
            snprintf(err, errlen, "%s: line %d: column '%s': '%s' is not a finite number",
                     t->path, rs_plot_table_line(t, r), t->cells[0][c], text ? text : "");
            return -1;
        }
        values[r - 1] = v * scale;
    }
    return 0;
}

rs_plot_csv_kind rs_plot_csv_kind_of(const rs_plot_table *t)
{
    if (t->rows < 1 || t->widths[0] < 1 || !t->cells[0][0]) return RS_CSV_OTHER;
    const char *first = t->cells[0][0];
    if (strcmp(first, "t_s") == 0 || (strcmp(first, "t") == 0 && rs_plot_table_column(t, "roll") >= 0))
        return RS_CSV_TRAJECTORY;
    int status = rs_plot_table_column(t, "status");
    if (status < 0 || rs_plot_table_column(t, "quarter_turns") < 0) return RS_CSV_OTHER;
    if (strcmp(first, "sample") == 0) return status >= 1 ? RS_CSV_MONTECARLO : RS_CSV_OTHER;
    return status >= 1 ? RS_CSV_SWEEP : RS_CSV_OTHER;
}

/* ---- the run directory ------------------------------------------------------------------- */

static int read_table_in(const char *dir, const char *name, rs_plot_table *t, char *err,
                         size_t errlen)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return rs_plot_table_read(path, t, err, errlen);
}

enum { TRAJECTORY_COLUMNS = 13 };

static int read_trajectory(const char *dir, rs_plot_run *run, char *err, size_t errlen)
{
    rs_plot_table t;
    if (read_table_in(dir, "trajectory.csv", &t, err, errlen) != 0) return -1;
    static const struct { const char *base; rs_plot_quantity q; } columns[TRAJECTORY_COLUMNS] = {
        {"t", RS_PQ_TIME}, {"x", RS_PQ_DISTANCE}, {"y", RS_PQ_DISTANCE}, {"z", RS_PQ_DISTANCE},
        {"roll", RS_PQ_ANGLE}, {"pitch", RS_PQ_ANGLE}, {"yaw", RS_PQ_ANGLE},
        {"vx", RS_PQ_SPEED}, {"vy", RS_PQ_SPEED}, {"vz", RS_PQ_SPEED},
        {"roll_rate", RS_PQ_RATE}, {"pitch_rate", RS_PQ_RATE}, {"yaw_rate", RS_PQ_RATE}};
    int n = t.rows - 1, status = 0;
    if (n < 2) {
        snprintf(err, errlen, "%s: fewer than two samples", t.path);
        status = -1;
    }
    double *values = status == 0 ? malloc((size_t)n * TRAJECTORY_COLUMNS * sizeof *values) : NULL;
    double *flags = status == 0 ? malloc((size_t)n * sizeof *flags) : NULL;
    run->samples = status == 0 ? calloc((size_t)n, sizeof *run->samples) : NULL;
    if (status == 0 && (!values || !flags || !run->samples)) {
        snprintf(err, errlen, "%s: out of memory", t.path);
        status = -1;
    }
    for (int k = 0; status == 0 && k < TRAJECTORY_COLUMNS; k++)
        status = rs_plot_table_numbers(&t, columns[k].base, columns[k].q, false,
                                       values + (size_t)k * n, err, errlen);
    if (status == 0) status = rs_plot_table_numbers(&t, "impact", RS_PQ_NONE, false, flags, err,
                                                    errlen);
    /* The orientation as a quaternion, when the trajectory has it (exact where the Euler
     * angles are not, at a pitch of 90 deg). */
    static const char *const quaternion[4] = {"qw", "qx", "qy", "qz"};
    bool has_q = status == 0 && rs_plot_table_column(&t, "qw") >= 0;
    double *q = has_q ? malloc(4 * (size_t)n * sizeof *q) : NULL;
    if (has_q && !q) {
        snprintf(err, errlen, "%s: out of memory", t.path);
        status = -1;
    }
    for (int k = 0; has_q && status == 0 && k < 4; k++)
        status = rs_plot_table_numbers(&t, quaternion[k], RS_PQ_NONE, false, q + (size_t)k * n,
                                       err, errlen);
    for (int i = 0; status == 0 && i < n; i++) {
        rs_plot_sample *s = &run->samples[i];
        double v[TRAJECTORY_COLUMNS];
        for (int k = 0; k < TRAJECTORY_COLUMNS; k++) v[k] = values[(size_t)k * n + i];
        *s = (rs_plot_sample){v[0], {v[1], v[2], v[3]}, v[4], v[5], v[6], {v[7], v[8], v[9]},
                              {v[10], v[11], v[12]}, flags[i] != 0.0, false, {1, 0, 0, 0}};
        if (q) {
            double norm = 0.0;
            for (int k = 0; k < 4; k++) {
                s->orientation[k] = q[(size_t)k * n + i];
                norm += s->orientation[k] * s->orientation[k];
            }
            s->has_orientation = norm > 0.5;
            for (int k = 0; k < 4 && s->has_orientation; k++) s->orientation[k] /= sqrt(norm);
        }
        if (i > 0 && s->t < run->samples[i - 1].t) {
            snprintf(err, errlen, "%s: line %d: time goes back", t.path, i + 2);
            status = -1;
        }
    }
    if (status == 0) run->sample_count = n;
    free(q);
    free(values);
    free(flags);
    rs_plot_table_free(&t);
    return status;
}

enum { IMPACT_COLUMNS = 7 };

static int read_impacts(const char *dir, rs_plot_run *run, char *err, size_t errlen)
{
    rs_plot_table t;
    if (read_table_in(dir, "impacts.csv", &t, err, errlen) != 0) return -1;
    static const struct { const char *base; rs_plot_quantity q; } columns[IMPACT_COLUMNS] = {
        {"time", RS_PQ_TIME}, {"roll", RS_PQ_ANGLE}, {"pz", RS_PQ_IMPULSE},
        {"py", RS_PQ_IMPULSE}, {"cx", RS_PQ_DISTANCE}, {"cy", RS_PQ_DISTANCE},
        {"cz", RS_PQ_DISTANCE}};
    int n = t.rows - 1, status = 0, part = rs_plot_table_column(&t, "part");
    if (part < 0) {
        snprintf(err, errlen, "%s: line 1: no column 'part'", t.path);
        status = -1;
    }
    double *values = malloc(((size_t)n + 1) * IMPACT_COLUMNS * sizeof *values);
    run->impacts = calloc((size_t)n + 1, sizeof *run->impacts);
    if (status == 0 && (!values || !run->impacts)) {
        snprintf(err, errlen, "%s: out of memory", t.path);
        status = -1;
    }
    for (int k = 0; status == 0 && k < IMPACT_COLUMNS; k++)
        status = rs_plot_table_numbers(&t, columns[k].base, columns[k].q, false,
                                       values + (size_t)k * n, err, errlen);
    for (int i = 0; status == 0 && i < n; i++) {
        rs_plot_impact *m = &run->impacts[i];
        double v[IMPACT_COLUMNS];
        for (int k = 0; k < IMPACT_COLUMNS; k++) v[k] = values[(size_t)k * n + i];
        const char *name = rs_plot_table_text(&t, i + 1, part);
        *m = (rs_plot_impact){.time = v[0], .roll = v[1], .pz = v[2], .py = v[3],
                              .contact = {v[4], v[5], v[6]}};
        snprintf(m->part, sizeof m->part, "%s", name ? name : "?");
    }
    if (status == 0) run->impact_count = n;
    free(values);
    rs_plot_table_free(&t);
    return status;
}

static int read_summary(const char *dir, rs_plot_run *run, char *err, size_t errlen)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    FILE *file = rs_open_regular_file(path, RS_MAX_JSON_BYTES, "RS_MAX_JSON_BYTES", err, errlen);
    if (!file) return -1;
    char *text = NULL;
    size_t length = 0, capacity = 0, n;
    char buffer[8192];
    bool fine = true;
    while (fine && (n = fread(buffer, 1, sizeof buffer, file)) > 0) {
        if (length + n + 1 > capacity) {
            capacity = 2 * (length + n + 1);
            char *grown = realloc(text, capacity);
            if (!grown) fine = false;
            else text = grown;
        }
        if (fine) {
            memcpy(text + length, buffer, n);
            length += n;
        }
    }
    fclose(file);
    cJSON *json = fine && text ? (text[length] = '\0', cJSON_Parse(text)) : NULL;
    free(text);
    if (!cJSON_IsObject(json)) {
        snprintf(err, errlen, "%s: not a JSON object", path);
        cJSON_Delete(json);
        return -1;
    }
    const cJSON *item;
    if (cJSON_IsString(item = cJSON_GetObjectItemCaseSensitive(json, "scenario")))
        snprintf(run->scenario_name, sizeof run->scenario_name, "%s", item->valuestring);
    if (cJSON_IsString(item = cJSON_GetObjectItemCaseSensitive(json, "vehicle")))
        snprintf(run->vehicle_name, sizeof run->vehicle_name, "%s", item->valuestring);
    if (cJSON_IsString(item = cJSON_GetObjectItemCaseSensitive(json, "scenario_file")))
        snprintf(run->scenario_file, sizeof run->scenario_file, "%s", item->valuestring);
    const char *overrides[RS_PLOT_MAX_OVERRIDES];
    int count = rs_summary_overrides(json, overrides, RS_PLOT_MAX_OVERRIDES);
    if (count < 0) {
        snprintf(err, errlen, "%s: 'overrides': expected a list of at most %d --set texts", path,
                 RS_PLOT_MAX_OVERRIDES);
        cJSON_Delete(json);
        return -1;
    }
    for (int i = 0; i < count; i++) {
        run->overrides[i] = strdup(overrides[i]);
        if (!run->overrides[i]) {
            snprintf(err, errlen, "%s: out of memory", path);
            cJSON_Delete(json);
            return -1;
        }
        run->override_count = i + 1;
    }
    if (!rs_summary_title(json, run->title, sizeof run->title)) run->title[0] = '\0';
    if (cJSON_IsString(item = cJSON_GetObjectItemCaseSensitive(json, "rest_orientation")))
        snprintf(run->rest, sizeof run->rest, "%s", item->valuestring);
    if (cJSON_IsString(item = cJSON_GetObjectItemCaseSensitive(json, "end")))
        snprintf(run->end, sizeof run->end, "%s", item->valuestring);
    if (cJSON_IsNumber(item = cJSON_GetObjectItemCaseSensitive(json, "quarter_turns")))
        run->quarter_turns = item->valueint;
    cJSON_Delete(json);
    return 0;
}

int rs_plot_run_read(const char *dir, rs_plot_run *run, char *err, size_t errlen)
{
    memset(run, 0, sizeof *run);
    snprintf(run->dir, sizeof run->dir, "%s", dir);
    struct stat st;
    if (stat(dir, &st) != 0) {
        snprintf(err, errlen, "%s: %s", dir, strerror(errno));
        return -1;
    }
    if (!S_ISDIR(st.st_mode)) {
        snprintf(err, errlen, "%s: not a directory or a CSV file", dir);
        return -1;
    }
    int status = read_trajectory(dir, run, err, errlen);
    if (status == 0) status = read_impacts(dir, run, err, errlen);
    if (status == 0) status = read_summary(dir, run, err, errlen);
    if (status != 0) rs_plot_run_free(run);
    return status;
}

void rs_plot_run_free(rs_plot_run *run)
{
    free(run->samples);
    free(run->impacts);
    for (int i = 0; i < run->override_count; i++) free(run->overrides[i]);
    run->override_count = 0;
    run->samples = NULL;
    run->impacts = NULL;
    run->sample_count = run->impact_count = 0;
}
