/* rollsim analyze: the motion analysis of SAE 2008-01-0178 (docs/model.md section 4) on a
 * trajectory: rollsim's own trajectory.csv or a tracked-motion CSV. The numbers come from
 * sim/analysis.c; this file reads the files, the options and prints. */
#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim/analysis.h"
#include "sim/base/domain.h"
#include "sim/base/error.h"
#include "tools/atomic_file.h"
#include "tools/cli.h"
#include "tools/csv_cells.h"
#include "tools/report.h"
#include "vehicle/vehicle.h"

static const rs_option_spec analyze_options[] = {
    {"step", RS_OPTION_QUANTITY, RS_DIM_TIME,
     "difference step dt of the centred differences (40ms; whole sampling periods)"},
    {"vehicle", RS_OPTION_TEXT, RS_DIM_NONE, "VEHICLE.yaml: mass and radii of gyration sqrt(I/m)"},
    {"mass", RS_OPTION_QUANTITY, RS_DIM_MASS, "vehicle mass (2038kg), with --k; or --weight"},
    {"weight", RS_OPTION_QUANTITY, RS_DIM_FORCE, "vehicle weight (4494lb), with --k; or --mass"},
    {"k", RS_OPTION_TEXT, RS_DIM_NONE,
     "radii of gyration ROLL[,PITCH,YAW] (2.12ft,4.36ft,4.43ft); left out: no term"},
    {"position-uncertainty", RS_OPTION_QUANTITY, RS_DIM_LENGTH,
     "of each CG coordinate of each sample (default 0)"},
    {"angle-uncertainty", RS_OPTION_QUANTITY, RS_DIM_ANGLE,
     "of each angle of each sample (default 0)"},
    {"force-threshold", RS_OPTION_QUANTITY, RS_DIM_NONE,
     "F_vertical/W above which an impact is detected (default 1.5)"},
    {"impact", RS_OPTION_TEXT, RS_DIM_NONE,
     "T0:T1[,T0:T1...]: impact windows instead of detection (0.16:0.39s,0.85:1.02s)"},
    {"compare", RS_OPTION_TEXT, RS_DIM_NONE,
     "SIM_DIR: set SIM_DIR/impacts.csv (rollsim run --out) beside the impacts"},
    {"columns", RS_OPTION_TEXT, RS_DIM_NONE,
     "the file's names for t,x,y,z,roll,pitch,yaw, in that order"},
    {"input-units", RS_OPTION_TEXT, RS_DIM_NONE,
     "TIME,LENGTH,ANGLE units of columns without a unit suffix or units row (s,ft,deg)"},
    {"fps", RS_OPTION_QUANTITY, RS_DIM_NONE,
     "frames per second of a video whose times were rounded (30): each sample on its frame"},
    {"series", RS_OPTION_TEXT, RS_DIM_NONE,
     "FILE: every sample's velocities, rates, accelerations, forces, energy"},
    {"units", RS_OPTION_TEXT, RS_DIM_NONE, "output units: si (default) or us"},
    {"json", RS_OPTION_FLAG, RS_DIM_NONE, "print JSON (SI values)"},
    {"csv", RS_OPTION_FLAG, RS_DIM_NONE, "print the impact table as CSV"},
};
enum { ANALYZE_OPTION_COUNT = sizeof analyze_options / sizeof analyze_options[0] };

enum { MAX_IMPACTS = RS_OPTION_LIST_MAX, MAX_LISTED_BREAKS = 8 };

void rs_help_analyze(FILE *out)
{
    fprintf(out,
            "usage: rollsim analyze TRAJECTORY.csv [--step 40ms] [--vehicle VEHICLE.yaml |\n"
            "           (--mass M | --weight W) --k ROLL[,PITCH,YAW]]\n"
            "           [--position-uncertainty DX] [--angle-uncertainty DA]\n"
            "           [--force-threshold 1.5 | --impact T0:T1 ...] [--compare SIM_DIR]\n"
            "           [--columns NAMES] [--input-units T,L,A] [--fps N]\n"
            "           [--series FILE] [--units si|us] [--json | --csv]\n\n"
            "The motion analysis SAE 2008-01-0178 made of its video (docs/model.md section 4),\n"
            "on rollsim's trajectory.csv (rollsim run --out) or a tracked-motion CSV with the\n"
            "columns t (or time), x, y, z (the CG; z up) and roll, pitch, yaw (z-y-x Euler\n"
            "angles), their units in a row under the header (t,x,y then s,m,m: a row whose\n"
            "cells are all unit names, 1 or empty; what rollsim writes), in each name as older\n"
            "files have them (t_s, x_m, x_ft, roll_deg, roll_rad), or given by --input-units.\n"
            "Planar data, what the paper measured, has t, y, z and roll only: the roll plane is\n"
            "then world y-z and x, pitch, yaw are 0 (energy with the roll radius of gyration of\n"
            "--k or --vehicle). Video-tracking exports (Tracker\n"
            "and the like) are read as they come: cells separated by commas, semicolons or\n"
            "tabs (sniffed from the header), decimal commas with semicolons or tabs, a one-cell\n"
            "title line above the header left out. Their times, rounded (30 fps to the\n"
            "millisecond: 0.033, 0.067, 0.100 s), look uneven: --fps N puts each sample on its\n"
            "frame, t = t0 + round((t - t0) N) / N.\n"
            "Rows of trajectory.csv with impact = 1 are event states off the sampling grid and\n"
            "are left out; a tracked row with an empty cell is a missing sample. Gaps, uneven\n"
            "intervals and wrapped angles (roll or yaw jumping by 360 deg: unwrapped) are\n"
            "reported; no estimate reaches across a gap or an uneven interval.\n\n"
            "Centred differences over +-dt give, at every sample:\n"
            "  v = (x(t+dt) - x(t-dt)) / 2dt      dv = sqrt(2) DX / 2dt\n"
            "  a = (v(t+dt) - v(t-dt)) / 2dt      da = sqrt(6) DX / 4dt^2\n"
            "  w = (angle(t+dt) - angle(t-dt)) / 2dt   dw = sqrt(2) DA / 2dt\n"
            "  F_ground/W = a_ground/g, F_vertical/W = a_vertical/g + 1\n"
            "  E = m/2 (v_xy^2 + v_z^2 + k_r^2 w_r^2 + k_p^2 w_p^2 + k_y^2 w_y^2)\n"
            "with DX, DA the uncertainties of one sample, independent between samples (so the\n"
            "sqrt(2), sqrt(6): model.md's dx/2dt is for the uncertainty of a displacement).\n"
            "The ground-plane velocity v_y is along t = (-sin yaw, cos yaw, 0): level, square to\n"
            "the heading, toward the vehicle's left side, as rollsim's impact model takes its\n"
            "roll plane (a driver's-side-leading roll has v_y > 0; in rollsim's J2114 runs\n"
            "yaw = -90 deg and t is world +x, the direction of travel). w is the roll rate.\n\n"
            "Impacts: where F_vertical/W exceeds the threshold, runs at most one step apart\n"
            "joined, runs shorter than one step dropped, and a run that meets a gap or the\n"
            "data's end reported but not measured (its impact may reach beyond it); or the\n"
            "--impact windows, widened to whole samples. Pre-impact\n"
            "values are taken one step before a window's first sample and post-impact values\n"
            "one step after its last, so that no sample of the window enters them. The changes\n"
            "dVy, dVz, dw = post - pre (uncertainty sqrt(d_pre^2 + d_post^2)) and the energy loss\n"
            "E_pre - E_post then span the window plus two steps: dVz includes gravity over that\n"
            "span (dt in --csv: the dt to give the impact model). With --compare, each measured\n"
            "impact is set beside the simulated one whose [time, time + dt] overlaps it most:\n"
            "its net change over dt (impacts.csv net_*: the impact's and that of any part in\n"
            "sustained contact during it, what a camera sees; dE is the model's eq. 5), the\n"
            "simulation referred to the measured pre/post times by free flight (v_z,i by\n"
            "-g (pre - time), dVz by -g (span - dt)), and the differences are given in units of\n"
            "the measurement uncertainty. An impact whose stencils another impact's window\n"
            "reaches into is marked '!' (neighbour_in_stencils in --json and --csv): its values\n"
            "hold part of that one.\n\n");
    rs_option_value values[ANALYZE_OPTION_COUNT];
    rs_option_set set = {"analyze", analyze_options, ANALYZE_OPTION_COUNT, values, {0}, 0};
    rs_print_option_help(&set, out);
    static const char *const examples[] = {
        "rollsim run configs/scenarios/j2114-ford-suv.yaml --out out",
        "rollsim analyze out/trajectory.csv --step 40ms --vehicle configs/vehicles/ford-explorer-1998.yaml \\",
        "    --position-uncertainty 1cm --angle-uncertainty 1deg --compare out",
        "rollsim analyze out/trajectory.csv --step 20ms --impact 0.16:0.39s --csv --units us",
        "# Tracker's export of a 30 fps video: a title line, t,y,z,roll over s,m,m,deg, times",
        "# rounded to the millisecond (tests/data/tracker-j2114-30fps.csv, from the J2114 run)",
        "rollsim analyze tests/data/tracker-j2114-30fps.csv --fps 30 --step 67ms --weight 4494lb \\",
        "    --k 2.12ft --position-uncertainty 5mm --angle-uncertainty 0.5deg --units us",
        NULL};
    rs_print_examples(out, examples);
}

/* ---- CSV cells (tools/csv_cells.c) ----------------------------------------------------- */

/* The file's cells, at least a header line and one row of data. */
static int read_cells(const char *path, rs_csv_cells *t, char *err, size_t errlen)
{
    if (rs_csv_read(path, t, err, errlen) != 0) return -1;
    if (t->rows >= 2) return 0;
    rs_csv_free(t);
    return rs_error(err, errlen, "%s: expected a header line and rows of data", path);
}


/* A finite number, or -1. */
static int parse_number(const char *text, double *value)
{
    if (!text) return -1;
    char *end = NULL;
    double v = strtod(text, &end);
    while (end && (*end == ' ' || *end == '\t' || *end == '\r')) end++;
    if (end == text || *end != '\0' || !isfinite(v)) return -1;
    *value = v;
    return 0;
}

/* ---- the table's layout ---------------------------------------------------------------- */

/* How a trajectory file lays its table out. rollsim's trajectory.csv: a header line, a units
 * row, then rows (an older one: the units in the names, no units row). A video-tracking tool's
 * export (Tracker and the like) may also have a title line above the header (the track's name:
 * one cell), a row of units under it ("t,x,y" then "s,m,m"), semicolons or tabs between the
 * cells and, then, decimal commas ("0,033"). The title line and the units row are taken out of
 * the cells (csv_cells.h); rs_csv_line gives a row's line in the file. */
typedef struct table_layout {
    char delimiter;
    int title_lines;             /* 0, or 1: a one-cell line above the header, left out */
    int units_line;              /* the file line of the units row, or 0 */
    int decimal_commas;          /* cells read with a decimal comma */
} table_layout;

/* The file line of a row of cells. */
static int line_of(const rs_csv_cells *t, int row) { return rs_csv_line(t, row); }

/* A title line: one cell not empty, above a wider line. */
static bool is_title_row(const rs_csv_cells *t)
{
    if (t->rows < 2 || t->widths[1] < 2) return false;
    int filled = 0;
    for (int c = 0; c < t->widths[0]; c++) filled += t->cells[0][c] != NULL;
    return filled == 1;
}

static void drop_first_row(rs_csv_cells *t)
{
    for (int c = 0; c < t->widths[0]; c++) free(t->cells[0][c]);
    free(t->cells[0]);
    memmove(t->cells, t->cells + 1, (size_t)(t->rows - 1) * sizeof *t->cells);
    memmove(t->widths, t->widths + 1, (size_t)(t->rows - 1) * sizeof *t->widths);
    t->rows--;
    t->lines_above++;
}

/* The trajectory's cells and how they are laid out: at least a header and a row of data. */
static int read_table(const char *path, rs_csv_cells *t, table_layout *layout, char *err,
                      size_t errlen)
{
    *layout = (table_layout){.delimiter = rs_csv_sniff_delimiter(path)};
    if (rs_csv_read_delimited(path, layout->delimiter, t, err, errlen) != 0) return -1;
    if (is_title_row(t)) drop_first_row(t);
    layout->title_lines = t->lines_above;
    if (rs_csv_take_units_row(t)) layout->units_line = rs_csv_units_line(t);
    if (layout->delimiter != ',') layout->decimal_commas = rs_csv_decimal_commas(t, 1);
    if (t->rows > 1) return 0;
    rs_csv_free(t);
    return rs_error(err, errlen, "%s: expected a header line and rows of data", path);
}

/* ---- the trajectory -------------------------------------------------------------------- */

enum { POSE_TIME, POSE_X, POSE_Y, POSE_Z, POSE_ROLL, POSE_PITCH, POSE_YAW, POSE_COLUMNS };

static const char *const pose_names[POSE_COLUMNS] = {"t", "x", "y", "z", "roll", "pitch", "yaw"};

static rs_dimension pose_dimension(int q)
{
    return q == POSE_TIME ? RS_DIM_TIME : q <= POSE_Z ? RS_DIM_LENGTH : RS_DIM_ANGLE;
}

/* The columns planar data leaves out: the roll plane is world y (yaw 0), z up. */
static bool outside_roll_plane(int q) { return q == POSE_X || q == POSE_PITCH || q == POSE_YAW; }

/* How the columns are named and what units bare ones are in. */
typedef struct column_spec {
    const char *names[POSE_COLUMNS];     /* --columns, or NULL: the default names */
    bool planar_names;                   /* --columns gave t,y,z,roll */
    char name_buffer[256];
    bool has_input_units;
    double input_scale[3];               /* time, length, angle */
} column_spec;

typedef struct pose_columns {
    int column[POSE_COLUMNS];            /* -1: not in the file (planar data) */
    double scale[POSE_COLUMNS];
    int event_column;                    /* trajectory.csv's impact flag, or -1 */
} pose_columns;

static double input_scale(const column_spec *spec, rs_dimension dim)
{
    return spec->input_scale[dim == RS_DIM_TIME ? 0 : dim == RS_DIM_LENGTH ? 1 : 2];
}

/* The unit of the column `name` (cell `column`): its suffix, the units row, or --input-units. */
static int column_unit(const rs_csv_cells *t, const char *path, const char *name, int column,
                       rs_dimension dim, const column_spec *spec, double *scale, char *err,
                       size_t errlen)
{
    const char *underscore = strrchr(name, '_');
    if (underscore && rs_csv_unit_scale(underscore + 1, dim, scale) == 0) return 0;
    const char *unit = rs_csv_unit(t, column);
    if (unit) {
        char symbol[32];
        if (rs_unit_scale(rs_csv_unit_symbol(unit, symbol, sizeof symbol), dim, scale) == 0)
            return 0;
        return rs_error(err, errlen, "%s: line %d: column '%s': unit '%s' is not %s %s unit "
                        "(expected one of %s)", path, rs_csv_units_line(t), name,
                        unit, rs_dimension_article(dim), rs_dimension_name(dim), rs_dimension_units(dim));
    }
    if (spec->has_input_units) {
        *scale = input_scale(spec, dim);
        return 0;
    }
    return rs_error(err, errlen, "%s: line %d: column '%s' has no %s unit: name it %s_UNIT "
                    "(UNIT one of %s), put a row of units under the header, or give "
                    "--input-units", path, line_of(t, 0), name, rs_dimension_name(dim), name,
                    rs_dimension_units(dim));
}

/* -1 with err; pc->column[q] is then -1 when the column is not in the file at all. */
static int locate_pose_column(const rs_csv_cells *t, const char *path, int q,
                              const column_spec *spec, pose_columns *pc, char *err,
                              size_t errlen)
{
    rs_dimension dim = pose_dimension(q);
    int *column = &pc->column[q];
    double *scale = &pc->scale[q];
    const char *name = spec->names[q] ? spec->names[q] : pose_names[q];
    if (!spec->names[q]) {
        if ((*column = rs_csv_unit_column(t, name, dim, scale)) >= 0) return 0;
        if (q == POSE_TIME && (*column = rs_csv_unit_column(t, "time", dim, scale)) >= 0)
            return 0;
    }
    *column = rs_csv_column(t, name);
    if (*column < 0 && q == POSE_TIME && !spec->names[q]) *column = rs_csv_column(t, name = "time");
    if (*column >= 0)
        return column_unit(t, path, name, *column, dim, spec, scale, err, errlen);
    if (spec->names[q])
        return rs_error(err, errlen, "%s: line %d: no column '%s' (from --columns)", path,
                        line_of(t, 0), name);
    return rs_error(err, errlen, "%s: line %d: no column '%s_UNIT' with %s %s unit (%s_%s, ...; "
                    "or name the columns with --columns; planar data: t, y, z, roll only)", path,
                    line_of(t, 0), name, rs_dimension_article(dim), rs_dimension_name(dim), name,
                    dim == RS_DIM_TIME ? "s" : dim == RS_DIM_LENGTH ? "m" : "deg");
}

/* Every column, or t, y, z, roll only (planar data, *planar set). */
static int locate_pose_columns(const rs_csv_cells *t, const char *path,
                               const column_spec *spec, pose_columns *pc, bool *planar,
                               char *err, size_t errlen)
{
    char first_absent[768] = "";
    int absent = 0, absent_outside = 0;
    for (int q = 0; q < POSE_COLUMNS; q++) {
        pc->column[q] = -1;
        pc->scale[q] = 1.0;
        if (spec->planar_names && outside_roll_plane(q)) {
            absent++;
            absent_outside++;
            continue;
        }
        char message[768];
        if (locate_pose_column(t, path, q, spec, pc, message, sizeof message) == 0)
            continue;
        if (pc->column[q] >= 0) return rs_error(err, errlen, "%s", message);
        if (absent++ == 0) snprintf(first_absent, sizeof first_absent, "%s", message);
        absent_outside += outside_roll_plane(q);
    }
    *planar = absent == 3 && absent_outside == 3;
    if (absent == 0 || *planar) return 0;
    return rs_error(err, errlen, "%s", first_absent);
}

/* What reading the file left out, and how it read it. */
typedef struct trajectory_report {
    int event_rows;              /* impact = 1 rows of trajectory.csv */
    int missing_rows;            /* rows with an empty cell */
    int missing_lines[MAX_LISTED_BREAKS];
    int roll_jumps, roll_first_line, yaw_jumps, yaw_first_line;
    table_layout layout;
    bool planar;                 /* t, y, z, roll only: x, pitch, yaw taken as 0 */
    double fps;                  /* --fps, or 0 */
    double frame_shift;          /* the largest change of a time put on its frame, s */
} trajectory_report;

typedef enum row_status { ROW_SAMPLE, ROW_EVENT, ROW_MISSING, ROW_BAD } row_status;

/* The largest magnitude of a pose column (SI): the times, distances and unwrapped angles a
 * tracked rollover can have, so that the differences and the unwrapping stay in range. */
static double pose_limit(int q)
{
    return q == POSE_TIME ? RS_MAX_TRACK_TIME
           : q <= POSE_Z  ? RS_MAX_STATE_DISTANCE
                          : RS_MAX_TRACK_ANGLE;
}

static bool pose_value_in_domain(int q, double value)
{
    return fabs(value) <= pose_limit(q);
}

static row_status read_pose_row(const rs_csv_cells *t, const char *path, int row,
                                const pose_columns *pc, rs_pose_sample *sample, char *err,
                                size_t errlen)
{
    double flag;
    if (pc->event_column >= 0 &&
        parse_number(rs_csv_text(t, row, pc->event_column), &flag) == 0 && flag != 0.0)
        return ROW_EVENT;
    double value[POSE_COLUMNS] = {0};
    bool missing = false;
    for (int q = 0; q < POSE_COLUMNS; q++) {
        if (pc->column[q] < 0) continue;   /* planar data: 0 */
        const char *text = rs_csv_text(t, row, pc->column[q]);
        if (pc->column[q] >= t->widths[row]) {
            rs_error(err, errlen, "%s: line %d: %d cells, but column '%s' is cell %d", path,
                     line_of(t, row), t->widths[row], t->cells[0][pc->column[q]],
                     pc->column[q] + 1);
            return ROW_BAD;
        }
        if (!text) { missing = true; continue; }
        if (parse_number(text, &value[q]) != 0) {
            rs_error(err, errlen, "%s: line %d: column '%s': '%s' is not a number", path,
                     line_of(t, row), t->cells[0][pc->column[q]], text);
            return ROW_BAD;
        }
        value[q] *= pc->scale[q];
        if (!pose_value_in_domain(q, value[q])) {
            rs_error(err, errlen, "%s: line %d: column '%s': %s is out of range, expected at most "
                     "%g %s in magnitude (docs/reliability.md)", path, line_of(t, row),
                     t->cells[0][pc->column[q]], text, pose_limit(q),
                     q == POSE_TIME ? "s" : q <= POSE_Z ? "m" : "rad");
            return ROW_BAD;
        }
    }
    if (missing) return ROW_MISSING;
    *sample = (rs_pose_sample){.time = value[POSE_TIME],
                               .position = {value[POSE_X], value[POSE_Y], value[POSE_Z]},
                               .roll = value[POSE_ROLL], .pitch = value[POSE_PITCH],
                               .yaw = value[POSE_YAW], .line = line_of(t, row)};
    return ROW_SAMPLE;
}

static int read_trajectory(const char *path, const column_spec *spec, rs_pose_sample **samples,
                           int *count, trajectory_report *report, char *err, size_t errlen)
{
    rs_csv_cells t;
    *report = (trajectory_report){0};
    if (read_table(path, &t, &report->layout, err, errlen) != 0) return -1;
    pose_columns pc;
    int status = locate_pose_columns(&t, path, spec, &pc, &report->planar, err, errlen);
    pc.event_column = rs_csv_column(&t, "impact");
    rs_pose_sample *out = status == 0 ? malloc((size_t)t.rows * sizeof *out) : NULL;
    if (status == 0 && !out) status = rs_error(err, errlen, "%s: out of memory", path);
    int n = 0;
    for (int row = 1; status == 0 && row < t.rows; row++) {
        row_status rs = read_pose_row(&t, path, row, &pc, &out[n], err, errlen);
        if (rs == ROW_BAD) status = -1;
        else if (rs == ROW_SAMPLE) n++;
        else if (rs == ROW_EVENT) report->event_rows++;
        else if (report->missing_rows++ < MAX_LISTED_BREAKS)
            report->missing_lines[report->missing_rows - 1] = line_of(&t, row);
    }
    rs_csv_free(&t);
    if (status != 0) {
        free(out);
        return -1;
    }
    *samples = out;
    *count = n;
    return 0;
}

static void unwrap_angles(rs_pose_sample *samples, int count, trajectory_report *report)
{
    int first;
    report->roll_jumps = rs_unwrap_roll(samples, count, &first);
    report->roll_first_line = first >= 0 ? samples[first].line : 0;
    report->yaw_jumps = rs_unwrap_yaw(samples, count, &first);
    report->yaw_first_line = first >= 0 ? samples[first].line : 0;
}

int rs_read_tracked_trajectory(const char *path, rs_pose_sample **samples, int *count, char *err,
                               size_t errlen)
{
    column_spec spec = {0};
    trajectory_report report;
    if (read_trajectory(path, &spec, samples, count, &report, err, errlen) != 0) return -1;
    unwrap_angles(*samples, *count, &report);
    return 0;
}

/* ---- the options ----------------------------------------------------------------------- */

static int read_column_spec(const rs_option_set *set, column_spec *spec, FILE *err)
{
    *spec = (column_spec){0};
    if (rs_option_is_set(set, "columns")) {
        snprintf(spec->name_buffer, sizeof spec->name_buffer, "%s",
                 rs_option(set, "columns")->text);
        int n = 0;
        for (char *save = NULL, *word = strtok_r(spec->name_buffer, ",", &save); word;
             word = strtok_r(NULL, ",", &save))
            if (n < POSE_COLUMNS) spec->names[n++] = word;
            else n++;
        if (n == 4) {   /* planar: t,y,z,roll */
            const char *planar[4] = {spec->names[0], spec->names[1], spec->names[2],
                                     spec->names[3]};
            for (int q = 0; q < POSE_COLUMNS; q++) spec->names[q] = NULL;
            spec->names[POSE_TIME] = planar[0];
            spec->names[POSE_Y] = planar[1];
            spec->names[POSE_Z] = planar[2];
            spec->names[POSE_ROLL] = planar[3];
            spec->planar_names = true;
        } else if (n != POSE_COLUMNS) {
            fprintf(err, "rollsim analyze: --columns: %d names, expected 7: t,x,y,z,roll,pitch,"
                         "yaw as the file names them (or 4, t,y,z,roll, for planar data)\n", n);
            return -1;
        }
    }
    if (!rs_option_is_set(set, "input-units")) return 0;
    char list[128];
    snprintf(list, sizeof list, "%s", rs_option(set, "input-units")->text);
    static const rs_dimension dims[3] = {RS_DIM_TIME, RS_DIM_LENGTH, RS_DIM_ANGLE};
    int n = 0;
    for (char *save = NULL, *word = strtok_r(list, ",", &save); word;
         word = strtok_r(NULL, ",", &save), n++)
        if (n >= 3 || rs_unit_scale(word, dims[n], &spec->input_scale[n]) != 0) {
            fprintf(err, "rollsim analyze: --input-units: expected TIME,LENGTH,ANGLE units "
                         "such as s,ft,deg; '%s' is not %s %s unit\n", word,
                    n < 3 ? rs_dimension_article(dims[n]) : "a",
                    n < 3 ? rs_dimension_name(dims[n]) : "fourth");
            return -1;
        }
    if (n != 3) {
        fprintf(err, "rollsim analyze: --input-units: expected three units TIME,LENGTH,ANGLE "
                     "(s,ft,deg)\n");
        return -1;
    }
    spec->has_input_units = true;
    return 0;
}

/* --k ROLL[,PITCH,YAW]: how many it gave. */
static int read_gyration_list(const rs_option_set *set, double gyration[3], FILE *err)
{
    char list[128], message[200];
    snprintf(list, sizeof list, "%s", rs_option(set, "k")->text);
    int n = 0;
    for (char *save = NULL, *word = strtok_r(list, ",", &save); word;
         word = strtok_r(NULL, ",", &save), n++) {
        if (n == 3) {
            fprintf(err, "rollsim analyze: --k: at most three radii ROLL,PITCH,YAW\n");
            return -1;
        }
        if (rs_parse_quantity(word, RS_DIM_LENGTH, &gyration[n], message, sizeof message) != 0 ||
            !(gyration[n] > 0.0)) {
            fprintf(err, "rollsim analyze: --k: %s\n",
                    gyration[n] > 0.0 ? message : "a radius of gyration must be > 0");
            return -1;
        }
    }
    return n;
}

/* --vehicle, or --mass/--weight with --k, or nothing (no energies). */
static int read_body(const rs_option_set *set, rs_motion_body *body, char *source, size_t size,
                     FILE *err)
{
    *body = (rs_motion_body){0};
    snprintf(source, size, "%s", "");
    bool vehicle = rs_option_is_set(set, "vehicle"), mass = rs_option_is_set(set, "mass");
    bool weight = rs_option_is_set(set, "weight"), k = rs_option_is_set(set, "k");
    if (vehicle && (mass || weight || k)) {
        fprintf(err, "rollsim analyze: give --vehicle, or --mass (or --weight) with --k, "
                     "not both\n");
        return -1;
    }
    if (vehicle) {
        rs_vehicle *v = malloc(sizeof *v);
        char message[512];
        const char *path = rs_option(set, "vehicle")->text;
        if (!v || rs_vehicle_load(path, v, message, sizeof message) != 0) {
            fprintf(err, "rollsim analyze: --vehicle: %s\n", v ? message : "out of memory");
            free(v);
            return -1;
        }
        body->mass = v->mass;
        for (int i = 0; i < 3; i++) body->gyration[i] = sqrt(v->inertia[i][i] / v->mass);
        snprintf(source, size, "%s", path);
        free(v);
        return 0;
    }
    if (mass && weight) {
        fprintf(err, "rollsim analyze: give --mass or --weight, not both\n");
        return -1;
    }
    if ((mass || weight) != k) {
        fprintf(err, "rollsim analyze: --%s needs %s\n", k ? "k" : mass ? "mass" : "weight",
                k ? "--mass or --weight" : "--k (the roll radius of gyration at least)");
        return -1;
    }
    if (!k) return 0;
    body->mass = mass ? rs_option(set, "mass")->value
                      : rs_option(set, "weight")->value / RS_STANDARD_GRAVITY;
    if (!(body->mass > 0.0)) {
        fprintf(err, "rollsim analyze: the mass must be > 0\n");
        return -1;
    }
    return read_gyration_list(set, body->gyration, err) < 0 ? -1 : 0;
}

static int read_motion_def(const rs_option_set *set, rs_motion_def *def, char *body_source,
                           size_t size, FILE *err)
{
    *def = rs_default_motion_def();
    if (rs_option_is_set(set, "step")) def->step = rs_option(set, "step")->value;
    if (rs_option_is_set(set, "position-uncertainty"))
        def->position_uncertainty = rs_option(set, "position-uncertainty")->value;
    if (rs_option_is_set(set, "angle-uncertainty"))
        def->angle_uncertainty = rs_option(set, "angle-uncertainty")->value;
    if (rs_option_is_set(set, "force-threshold"))
        def->force_threshold = rs_option(set, "force-threshold")->value;
    if (!(def->step > 0.0) || def->position_uncertainty < 0.0 || def->angle_uncertainty < 0.0) {
        fprintf(err, "rollsim analyze: --step must be > 0 and the uncertainties >= 0\n");
        return -1;
    }
    return read_body(set, &def->body, body_source, size, err);
}

/* --impact "T0:T1,T0:T1": how many windows, or -1. */
static int read_impact_windows(const rs_option_set *set, rs_impact_window *windows, FILE *err)
{
    char list[4096];
    snprintf(list, sizeof list, "%s", rs_option(set, "impact")->text);
    int n = 0;
    for (char *save = NULL, *word = strtok_r(list, ",", &save); word;
         word = strtok_r(NULL, ",", &save)) {
        char message[256];
        if (n == MAX_IMPACTS) {
            fprintf(err, "rollsim analyze: --impact: more than %d windows\n", MAX_IMPACTS);
            return -1;
        }
        windows[n] = (rs_impact_window){0};
        if (rs_parse_range(word, RS_DIM_TIME, &windows[n].start, &windows[n].end, message,
                           sizeof message) != 0) {
            fprintf(err, "rollsim analyze: --impact: %s\n", message);
            return -1;
        }
        n++;
    }
    return n;
}

/* ---- the simulation's impacts ---------------------------------------------------------- */

typedef struct simulated_impacts {
    char path[512];
    int count;
    rs_simulated_impact impact[MAX_IMPACTS];
    char label[MAX_IMPACTS][16], part[MAX_IMPACTS][32];
} simulated_impacts;

static double sim_cell(const rs_csv_cells *t, const char *path, int row, const char *base,
                       rs_dimension dim, int *failed, char *err, size_t errlen)
{
    double scale, value = NAN;
    if (*failed) return NAN;
    int c = rs_csv_unit_column(t, base, dim, &scale);
    if (c < 0) {
        *failed = rs_error(err, errlen, "%s: line 1: no column '%s' with %s %s unit in the "
                           "units row (or '%s_UNIT')", path, base, rs_dimension_article(dim),
                           rs_dimension_name(dim), base);
        return NAN;
    }
    const char *text = rs_csv_text(t, row, c);
    if (parse_number(text, &value) != 0)
        *failed = rs_error(err, errlen, "%s: line %d: column '%s': '%s' is not a number", path,
                           rs_csv_line(t, row), t->cells[0][c], text ? text : "");
    return value * scale;
}

static int read_simulated_impacts(const char *dir, simulated_impacts *sim, char *err,
                                  size_t errlen)
{
    snprintf(sim->path, sizeof sim->path, "%s/impacts.csv", dir);
    rs_csv_cells t;
    if (read_cells(sim->path, &t, err, errlen) != 0) return -1;
    int failed = 0;
    sim->count = 0;
    for (int row = 1; row < t.rows && !failed && sim->count < MAX_IMPACTS; row++) {
        rs_simulated_impact *s = &sim->impact[sim->count];
        const char *p = sim->path;
        s->time = sim_cell(&t, p, row, "time", RS_DIM_TIME, &failed, err, errlen);
        s->duration = sim_cell(&t, p, row, "dt", RS_DIM_TIME, &failed, err, errlen);
        s->before.ground = sim_cell(&t, p, row, "vy_i", RS_DIM_SPEED, &failed, err, errlen);
        s->before.vertical = sim_cell(&t, p, row, "vz_i", RS_DIM_SPEED, &failed, err, errlen);
        s->before.roll_rate = sim_cell(&t, p, row, "w_i", RS_DIM_ANGULAR_RATE, &failed, err,
                                       errlen);
        /* What the vehicle did over dt (net_*, the impact and any sustained contact during
         * it), which is what a measurement sees; the model's own dV's in files without it. */
        double scale;
        const char *prefix = rs_csv_unit_column(&t, "net_dvy", RS_DIM_SPEED, &scale) >= 0 ? "net_"
                                                                                        : "";
        char name[16];
        snprintf(name, sizeof name, "%sdvy", prefix);
        s->change.ground = sim_cell(&t, p, row, name, RS_DIM_SPEED, &failed, err, errlen);
        snprintf(name, sizeof name, "%sdvz", prefix);
        s->change.vertical = sim_cell(&t, p, row, name, RS_DIM_SPEED, &failed, err, errlen);
        snprintf(name, sizeof name, "%sdw", prefix);
        s->change.roll_rate = sim_cell(&t, p, row, name, RS_DIM_ANGULAR_RATE, &failed, err,
                                       errlen);
        s->energy_loss = sim_cell(&t, p, row, "de", RS_DIM_ENERGY, &failed, err, errlen);
        const char *label = rs_csv_text(&t, row, rs_csv_column(&t, "impact"));
        const char *part = rs_csv_text(&t, row, rs_csv_column(&t, "part"));
        snprintf(sim->label[sim->count], sizeof sim->label[0], "%s", label ? label : "?");
        snprintf(sim->part[sim->count], sizeof sim->part[0], "%s", part ? part : "");
        sim->count++;
    }
    rs_csv_free(&t);
    return failed ? -1 : 0;
}

/* ---- the analysis ---------------------------------------------------------------------- */

typedef struct analysis {
    const char *path;
    rs_unit_system units;
    double fps;                  /* --fps, or 0 */
    rs_motion_def def;
    char body_source[256];
    trajectory_report report;
    rs_motion_series series;
    bool detected;               /* windows from the force, not --impact */
    int window_count;            /* found (may exceed the impacts measured) */
    int impact_count;
    rs_measured_impact impact[MAX_IMPACTS];
    char skipped[4][512];        /* detected windows that could not be measured */
    int skipped_count;
    simulated_impacts *sim;      /* --compare, else NULL */
    int match[MAX_IMPACTS];      /* index into sim, -1 */
    bool crowded[MAX_IMPACTS];   /* another impact reaches into its pre- or post-impact stencil */
    rs_impact_comparison comparison[MAX_IMPACTS];
} analysis;

static int measure_impacts(analysis *a, const rs_impact_window *windows, int count, FILE *err)
{
    for (int i = 0; i < count; i++) {
        char message[512];
        if (rs_measure_impact(&a->series, windows[i], &a->impact[a->impact_count], message,
                              sizeof message) == 0) {
            a->impact_count++;
            continue;
        }
        if (!a->detected) {
            fprintf(err, "rollsim analyze: %s: %s\n", a->path, message);
            return -1;
        }
        if (a->skipped_count < 4)
            snprintf(a->skipped[a->skipped_count], sizeof a->skipped[0], "%s", message);
        a->skipped_count++;
    }
    return 0;
}

/* Whether another impact's window reaches into impact i's pre-impact stencil [pre - step, window
 * start] or its post-impact one [window end, post + step]: its changes then hold part of that
 * impact, which a shorter step may keep out. */
static void mark_crowded(analysis *a)
{
    double h = a->series.step;
    for (int i = 0; i < a->impact_count; i++) {
        const rs_measured_impact *m = &a->impact[i];
        a->crowded[i] = false;
        for (int j = 0; j < a->impact_count; j++) {
            const rs_impact_window *w = &a->impact[j].window;
            if (j == i) continue;
            if ((w->end > m->pre_time - h && w->start < m->window.start) ||
                (w->start < m->post_time + h && w->end > m->window.end))
                a->crowded[i] = true;
        }
    }
}

static void compare_impacts(analysis *a)
{
    for (int i = 0; i < a->impact_count; i++) {
        a->match[i] = rs_match_simulated_impact(&a->impact[i], a->sim->impact, a->sim->count);
        if (a->match[i] >= 0)
            rs_compare_impact(&a->impact[i], &a->sim->impact[a->match[i]], a->def.gravity,
                              &a->comparison[i]);
    }
}

/* ---- printing -------------------------------------------------------------------------- */

static double out_value(double si, rs_dimension dim, rs_unit_system u)
{
    return rs_to_output(si, dim, u);
}

static const char *unit_of(rs_dimension dim, rs_unit_system u) { return rs_output_unit(dim, u); }

/* "13.30 ± 0.18" in the output unit. */
static const char *format_measured(char *buf, size_t size, rs_measured m, rs_dimension dim,
                                   rs_unit_system u, int decimals)
{
    snprintf(buf, size, "%.*f ± %.*f", decimals, out_value(m.value, dim, u), decimals,
             out_value(m.uncertainty, dim, u));
    return buf;
}

/* How the file was read, when it was not as rollsim writes it. */
static void print_layout(FILE *out, const trajectory_report *r)
{
    const table_layout *l = &r->layout;
    if (l->delimiter != ',' || l->decimal_commas > 0)
        fprintf(out, "  cells separated by %s%s\n", l->delimiter == '\t' ? "tabs" : "semicolons",
                l->decimal_commas > 0 ? ", decimal commas" : "");
    if (l->title_lines > 0) fprintf(out, "  line 1 (a title) left out; the header is line 2\n");
    if (l->units_line > 0)
        fprintf(out, "  units from the row under the header (line %d)\n", l->units_line);
    if (r->planar)
        fprintf(out, "  planar data (t, y, z, roll): the roll plane is world y-z; x, pitch and "
                     "yaw taken as 0\n");
}

static void print_sampling(FILE *out, const analysis *a)
{
    const rs_motion_series *s = &a->series;
    const rs_sampling *sp = &s->sampling;
    const trajectory_report *r = &a->report;
    print_layout(out, r);
    fprintf(out, "  %d samples every %.4g ms, %.4g s to %.4g s\n", s->count, 1000.0 * sp->period,
            s->estimates[0].time, s->estimates[s->count - 1].time);
    if (r->fps > 0.0)
        fprintf(out, "  times put on the frames of %.6g fps (--fps): moved by %.3g ms at most\n",
                r->fps, 1000.0 * r->frame_shift);
    if (r->event_rows > 0)
        fprintf(out, "  %d event rows (impact = 1: the state at a touchdown, off the sampling "
                     "grid) left out\n", r->event_rows);
    if (r->missing_rows > 0) {
        fprintf(out, "  %d row%s with an empty cell left out as missing samples (line",
                r->missing_rows, r->missing_rows == 1 ? "" : "s");
        for (int i = 0; i < r->missing_rows && i < MAX_LISTED_BREAKS; i++)
            fprintf(out, "%s %d", i ? "," : "", r->missing_lines[i]);
        fprintf(out, "%s)\n", r->missing_rows > MAX_LISTED_BREAKS ? ", ..." : "");
    }
    if (s->break_count == 0) fprintf(out, "  even sampling: no gaps, no uneven intervals\n");
    else
        fprintf(out, "  %d gap%s (%d sample%s missing) and %d uneven interval%s; no estimate "
                     "reaches across them:\n", sp->gap_count, sp->gap_count == 1 ? "" : "s",
                sp->missing_count, sp->missing_count == 1 ? "" : "s", sp->uneven_count, sp->uneven_count == 1 ? "" : "s");
    if (sp->uneven_count > 0 && r->fps == 0.0)
        fprintf(out, "  (video times written rounded, 0.033, 0.067, 0.100 s at 30 fps, look "
                     "uneven: --fps N puts each sample on its frame)\n");
    for (int i = 0; i < s->break_count && i < MAX_LISTED_BREAKS; i++) {
        const rs_sampling_break *b = &s->breaks[i];
        fprintf(out, "    %.6g s to %.6g s (before line %d): ", b->from, b->to, b->line);
        if (b->missing > 0) fprintf(out, "%d sample%s missing\n", b->missing,
                                    b->missing == 1 ? "" : "s");
        else fprintf(out, "uneven interval of %.4g ms\n", 1000.0 * (b->to - b->from));
    }
    if (s->break_count > MAX_LISTED_BREAKS)
        fprintf(out, "    ... and %d more\n", s->break_count - MAX_LISTED_BREAKS);
    if (r->roll_jumps > 0)
        fprintf(out, "  roll was wrapped: unwrapped, %d jump%s of 360 deg removed (the first "
                     "at line %d)\n", r->roll_jumps, r->roll_jumps == 1 ? "" : "s",
                r->roll_first_line);
    if (r->yaw_jumps > 0)
        fprintf(out, "  yaw was wrapped: unwrapped, %d jump%s of 360 deg removed (the first at "
                     "line %d)\n", r->yaw_jumps, r->yaw_jumps == 1 ? "" : "s", r->yaw_first_line);
}

static void print_settings(FILE *out, const analysis *a)
{
    const rs_motion_def *d = &a->def;
    rs_unit_system u = a->units;
    char dx[48], da[48];
    fprintf(out, "  step dt %.4g ms (%d sampling period%s", 1000.0 * a->series.step,
            a->series.step_samples, a->series.step_samples == 1 ? "" : "s");
    if (fabs(a->series.step - d->step) > 0.01 * a->series.sampling.period)
        fprintf(out, "; %.4g ms asked", 1000.0 * d->step);
    fprintf(out, "), uncertainty per sample: position %s, angle %s\n",
            rs_format_quantity(dx, sizeof dx, d->position_uncertainty, RS_DIM_LENGTH, u, 3),
            rs_format_quantity(da, sizeof da, d->angle_uncertainty, RS_DIM_ANGLE, u, 2));
    if (d->position_uncertainty == 0.0 && d->angle_uncertainty == 0.0)
        fprintf(out, "  (no --position-uncertainty or --angle-uncertainty: every ± is 0)\n");
    if (d->body.mass > 0.0) {
        char m[48], k[3][48];
        for (int i = 0; i < 3; i++)
            rs_format_quantity(k[i], sizeof k[i], d->body.gyration[i], RS_DIM_LENGTH, u, 2);
        fprintf(out, "  body%s%s: %s, k roll %s, pitch %s, yaw %s", a->body_source[0] ? " " : "",
                a->body_source, rs_format_quantity(m, sizeof m, d->body.mass, RS_DIM_MASS, u, 0),
                k[0], k[1], k[2]);
        fprintf(out, "%s\n", d->body.gyration[1] > 0.0 && d->body.gyration[2] > 0.0
                                 ? "" : " (a radius of 0 leaves its term out of E)");
    } else {
        fprintf(out, "  no body (--vehicle, or --mass with --k): no energies\n");
    }
    fprintf(out, "  v_y along t = (-sin yaw, cos yaw, 0): level, square to the heading, toward "
                 "the vehicle's left\n");
}

static void print_table_header(FILE *out, const analysis *a)
{
    rs_unit_system u = a->units;
    const char *v = unit_of(RS_DIM_SPEED, u), *w = unit_of(RS_DIM_ANGULAR_RATE, u);
    const char *e = unit_of(RS_DIM_ENERGY, u);
    fprintf(out, "\n%-3s %-15s %-15s %6s %15s %15s %17s %15s %15s %17s %19s %13s\n", "#",
            "window", "pre, post", "Fz", "vy_i", "vz_i", "w_i", "dVy", "dVz", "dw", "dE", "dE");
    char units[12][24] = {"", "[s]", "[s]", "[W]"};
    const char *names[8] = {v, v, w, v, v, w, e, "%"};
    for (int i = 0; i < 8; i++) snprintf(units[4 + i], sizeof units[0], "[%s]", names[i]);
    fprintf(out, "%-3s %-15s %-15s %6s %15s %15s %17s %15s %15s %17s %19s %13s\n", units[0],
            units[1], units[2], units[3], units[4], units[5], units[6], units[7], units[8],
            units[9], units[10], units[11]);
}

static void print_impact_row(FILE *out, const analysis *a, int i)
{
    const rs_measured_impact *m = &a->impact[i];
    rs_unit_system u = a->units;
    char window[32], times[32], c[8][48];
    snprintf(window, sizeof window, "%.3f-%.3f", m->window.start, m->window.end);
    snprintf(times, sizeof times, "%.3f, %.3f", m->pre_time, m->post_time);
    format_measured(c[0], sizeof c[0], m->before.ground, RS_DIM_SPEED, u, 2);
    format_measured(c[1], sizeof c[1], m->before.vertical, RS_DIM_SPEED, u, 2);
    format_measured(c[2], sizeof c[2], m->before.roll_rate, RS_DIM_ANGULAR_RATE, u, 1);
    format_measured(c[3], sizeof c[3], m->change.ground, RS_DIM_SPEED, u, 2);
    format_measured(c[4], sizeof c[4], m->change.vertical, RS_DIM_SPEED, u, 2);
    format_measured(c[5], sizeof c[5], m->change.roll_rate, RS_DIM_ANGULAR_RATE, u, 1);
    snprintf(c[6], sizeof c[6], "-");
    snprintf(c[7], sizeof c[7], "-");
    if (m->has_energy) {
        format_measured(c[6], sizeof c[6], m->energy_loss, RS_DIM_ENERGY, u, 0);
        snprintf(c[7], sizeof c[7], "%.1f ± %.1f", 100.0 * m->energy_loss_fraction.value,
                 100.0 * m->energy_loss_fraction.uncertainty);
    }
    fprintf(out, "%2d%c %-15s %-15s %6.2f %15s %15s %17s %15s %15s %17s %19s %13s\n", i + 1,
            a->crowded[i] ? '!' : ' ', window, times, m->peak_vertical_force, c[0], c[1], c[2], c[3], c[4], c[5], c[6],
            c[7]);
}

static void print_impacts(FILE *out, const analysis *a)
{
    if (a->detected)
        fprintf(out, "\nimpacts: %d where F_vertical/W > %.3g (runs at most one step apart "
                     "joined, shorter than one step dropped)\n", a->window_count,
                a->def.force_threshold);
    else
        fprintf(out, "\nimpacts: %d windows given by --impact\n", a->impact_count);
    fprintf(out, "pre-impact values one step before each window, post-impact one step after it; "
                 "changes = post - pre\n");
    for (int i = 0; i < a->skipped_count && i < 4; i++)
        fprintf(out, "  not measured: %s\n", a->skipped[i]);
    if (a->window_count > MAX_IMPACTS)
        fprintf(out, "  only the first %d windows are measured\n", MAX_IMPACTS);
    if (a->impact_count == 0) return;
    print_table_header(out, a);
    int crowded = 0;
    for (int i = 0; i < a->impact_count; i++) {
        print_impact_row(out, a, i);
        crowded += a->crowded[i];
    }
    if (crowded > 0)
        fprintf(out, "  ! another impact lies within one step of its window, in its pre- or "
                     "post-impact stencil: its values hold part of that impact (a shorter --step "
                     "may separate them)\n");
}

static void print_comparison_line(FILE *out, const char *label, rs_measured m, double sim,
                                  double z, rs_dimension dim, rs_unit_system u, int decimals)
{
    char meas[48], zs[16] = "-";
    format_measured(meas, sizeof meas, m, dim, u, decimals);
    if (isfinite(z)) snprintf(zs, sizeof zs, "%+.2f", z);
    fprintf(out, "    %-5s %20s %12.*f %+12.*f %10s  %s\n", label, meas, decimals,
            out_value(sim, dim, u), decimals, out_value(sim - m.value, dim, u), zs,
            unit_of(dim, u));
}

static void print_comparison(FILE *out, const analysis *a)
{
    rs_unit_system u = a->units;
    fprintf(out, "\ncompared with %s (%d simulated impacts): each one's net change over its dt "
                 "(sustained contact during it included), referred to the measured pre/post "
                 "times by free flight\n", a->sim->path, a->sim->count);
    for (int i = 0; i < a->impact_count; i++) {
        int s = a->match[i];
        if (s < 0) {
            fprintf(out, "  impact %d: no simulated impact overlaps it\n", i + 1);
            continue;
        }
        const rs_simulated_impact *si = &a->sim->impact[s];
        const rs_impact_comparison *c = &a->comparison[i];
        const rs_measured_impact *m = &a->impact[i];
        fprintf(out, "  impact %d: simulated impact %s (%s) at %.3f s, dt %.3f s\n", i + 1,
                a->sim->label[s], a->sim->part[s], si->time, si->duration);
        fprintf(out, "    %-5s %20s %12s %12s %10s\n", "", "measured", "simulated",
                "difference", "diff/unc");
        print_comparison_line(out, "vy_i", m->before.ground, c->before.ground, c->before_z.ground,
                              RS_DIM_SPEED, u, 2);
        print_comparison_line(out, "vz_i", m->before.vertical, c->before.vertical,
                              c->before_z.vertical, RS_DIM_SPEED, u, 2);
        print_comparison_line(out, "w_i", m->before.roll_rate, c->before.roll_rate,
                              c->before_z.roll_rate, RS_DIM_ANGULAR_RATE, u, 1);
        print_comparison_line(out, "dVy", m->change.ground, c->change.ground, c->change_z.ground,
                              RS_DIM_SPEED, u, 2);
        print_comparison_line(out, "dVz", m->change.vertical, c->change.vertical,
                              c->change_z.vertical, RS_DIM_SPEED, u, 2);
        print_comparison_line(out, "dw", m->change.roll_rate, c->change.roll_rate,
                              c->change_z.roll_rate, RS_DIM_ANGULAR_RATE, u, 1);
        if (m->has_energy)
            print_comparison_line(out, "dE", m->energy_loss, c->energy_loss, c->energy_loss_z,
                                  RS_DIM_ENERGY, u, 0);
    }
}

static void print_text(FILE *out, const analysis *a)
{
    fprintf(out, "Motion analysis of %s (SAE 2008-01-0178, docs/model.md section 4), units %s\n",
            a->path, a->units == RS_UNITS_US ? "US" : "SI");
    print_sampling(out, a);
    print_settings(out, a);
    print_impacts(out, a);
    if (a->sim) print_comparison(out, a);
}

/* ---- CSV ------------------------------------------------------------------------------- */

/* The columns as the impact table (tests/data/impacts-2008-01-0178.csv) names them, so that
 * they read back with rollsim fit-impact --csv once phi and r are added; the units in the units
 * row (csv_cells.h). */
enum { MAX_CSV_COLUMNS = 64 };

static void add_heading(rs_csv_heading *columns, int *count, const char *name, const char *unit)
{
    if (*count < MAX_CSV_COLUMNS) columns[(*count)++] = (rs_csv_heading){name, unit};
}

static void print_csv_header(FILE *out, const analysis *a)
{
    rs_unit_system u = a->units;
    const char *v = unit_of(RS_DIM_SPEED, u), *e = unit_of(RS_DIM_ENERGY, u);
    const char *w = unit_of(RS_DIM_ANGULAR_RATE, u);
    rs_csv_heading columns[MAX_CSV_COLUMNS];
    int n = 0;
    static const char *const times[] = {"window_start", "window_end", "pre", "post", "dt"};
    add_heading(columns, &n, "impact", "1");
    for (int k = 0; k < 5; k++) add_heading(columns, &n, times[k], "s");
    add_heading(columns, &n, "peak_fz_w", "1");
    add_heading(columns, &n, "peak_fy_w", "1");
    static const char *const measured[][2] = {
        {"vy_i", "vy_i_unc"}, {"vz_i", "vz_i_unc"}, {"w_i", "w_i_unc"},
        {"video_dvy", "dvy_unc"}, {"video_dvz", "dvz_unc"}, {"video_dw", "dw_unc"}};
    for (int k = 0; k < 6; k++) {
        const char *unit = k % 3 == 2 ? w : v;
        add_heading(columns, &n, measured[k][0], unit);
        add_heading(columns, &n, measured[k][1], unit);
    }
    if (a->def.body.mass > 0.0) {
        add_heading(columns, &n, "mass", unit_of(RS_DIM_MASS, u));
        add_heading(columns, &n, "k_roll", unit_of(RS_DIM_LENGTH, u));
        add_heading(columns, &n, "video_de", e);
        add_heading(columns, &n, "video_de_unc", e);
        add_heading(columns, &n, "video_de_share", "%");
        add_heading(columns, &n, "video_de_share_unc", "%");
    }
    if (a->sim) {
        static const char *const sim[] = {"sim_vy_i", "sim_vz_i", "sim_w_i", "sim_dvy",
                                          "sim_dvz", "sim_dw", "sim_de"};
        static const char *const z[] = {"z_vy_i", "z_vz_i", "z_w_i", "z_dvy", "z_dvz", "z_dw",
                                        "z_de"};
        add_heading(columns, &n, "sim_impact", "");
        for (int k = 0; k < 7; k++)
            add_heading(columns, &n, sim[k], k == 6 ? e : k % 3 == 2 ? w : v);
        for (int k = 0; k < 7; k++) add_heading(columns, &n, z[k], "1");
    }
    add_heading(columns, &n, "neighbour_in_stencils", "1");
    rs_csv_write_headings(out, columns, n);
}

static void csv_measured(FILE *out, rs_measured m, rs_dimension dim, rs_unit_system u)
{
    fprintf(out, ",%.6g,%.6g", out_value(m.value, dim, u), out_value(m.uncertainty, dim, u));
}

static void csv_number(FILE *out, double value)
{
    if (isfinite(value)) fprintf(out, ",%.6g", value);
    else fprintf(out, ",");
}

static void print_csv_comparison(FILE *out, const analysis *a, int i)
{
    rs_unit_system u = a->units;
    int s = a->match[i];
    if (s < 0) {
        fprintf(out, ",,,,,,,,,,,,,,,");
        return;
    }
    const rs_impact_comparison *c = &a->comparison[i];
    fprintf(out, ",%s", a->sim->label[s]);
    csv_number(out, out_value(c->before.ground, RS_DIM_SPEED, u));
    csv_number(out, out_value(c->before.vertical, RS_DIM_SPEED, u));
    csv_number(out, out_value(c->before.roll_rate, RS_DIM_ANGULAR_RATE, u));
    csv_number(out, out_value(c->change.ground, RS_DIM_SPEED, u));
    csv_number(out, out_value(c->change.vertical, RS_DIM_SPEED, u));
    csv_number(out, out_value(c->change.roll_rate, RS_DIM_ANGULAR_RATE, u));
    csv_number(out, out_value(c->energy_loss, RS_DIM_ENERGY, u));
    const double z[7] = {c->before_z.ground, c->before_z.vertical, c->before_z.roll_rate,
                         c->change_z.ground, c->change_z.vertical, c->change_z.roll_rate,
                         c->energy_loss_z};
    for (int k = 0; k < 7; k++) csv_number(out, z[k]);
}

static void print_csv(FILE *out, const analysis *a)
{
    rs_unit_system u = a->units;
    print_csv_header(out, a);
    for (int i = 0; i < a->impact_count; i++) {
        const rs_measured_impact *m = &a->impact[i];
        fprintf(out, "%d,%.6g,%.6g,%.6g,%.6g,%.6g", i + 1, m->window.start, m->window.end,
                m->pre_time, m->post_time, m->post_time - m->pre_time);
        csv_number(out, m->peak_vertical_force);
        csv_number(out, m->peak_ground_force);
        csv_measured(out, m->before.ground, RS_DIM_SPEED, u);
        csv_measured(out, m->before.vertical, RS_DIM_SPEED, u);
        csv_measured(out, m->before.roll_rate, RS_DIM_ANGULAR_RATE, u);
        csv_measured(out, m->change.ground, RS_DIM_SPEED, u);
        csv_measured(out, m->change.vertical, RS_DIM_SPEED, u);
        csv_measured(out, m->change.roll_rate, RS_DIM_ANGULAR_RATE, u);
        if (a->def.body.mass > 0.0) {
            fprintf(out, ",%.6g,%.6g", out_value(a->def.body.mass, RS_DIM_MASS, u),
                    out_value(a->def.body.gyration[0], RS_DIM_LENGTH, u));
            if (m->has_energy) {
                csv_measured(out, m->energy_loss, RS_DIM_ENERGY, u);
                fprintf(out, ",%.4g,%.4g", 100.0 * m->energy_loss_fraction.value,
                        100.0 * m->energy_loss_fraction.uncertainty);
            } else {
                fprintf(out, ",,,,");
            }
        }
        if (a->sim) print_csv_comparison(out, a, i);
        fprintf(out, ",%d\n", a->crowded[i] ? 1 : 0);
    }
}

/* ---- JSON ------------------------------------------------------------------------------ */

static void add_measured(cJSON *o, const char *name, rs_measured m)
{
    char unc[64];
    snprintf(unc, sizeof unc, "%s_unc", name);
    cJSON_AddNumberToObject(o, name, m.value);
    cJSON_AddNumberToObject(o, unc, m.uncertainty);
}

static void add_number(cJSON *o, const char *name, double value)
{
    if (isfinite(value)) cJSON_AddNumberToObject(o, name, value);
    else cJSON_AddNullToObject(o, name);
}

static cJSON *comparison_json(const analysis *a, int i)
{
    int s = a->match[i];
    if (s < 0) return cJSON_CreateNull();
    const rs_impact_comparison *c = &a->comparison[i];
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "impact", a->sim->label[s]);
    cJSON_AddStringToObject(o, "part", a->sim->part[s]);
    cJSON_AddNumberToObject(o, "time", a->sim->impact[s].time);
    cJSON_AddNumberToObject(o, "dt", a->sim->impact[s].duration);
    add_number(o, "vy_i", c->before.ground);
    add_number(o, "vz_i", c->before.vertical);
    add_number(o, "w_i", c->before.roll_rate);
    add_number(o, "dvy", c->change.ground);
    add_number(o, "dvz", c->change.vertical);
    add_number(o, "dw", c->change.roll_rate);
    add_number(o, "de", c->energy_loss);
    cJSON *z = cJSON_AddObjectToObject(o, "z");
    add_number(z, "vy_i", c->before_z.ground);
    add_number(z, "vz_i", c->before_z.vertical);
    add_number(z, "w_i", c->before_z.roll_rate);
    add_number(z, "dvy", c->change_z.ground);
    add_number(z, "dvz", c->change_z.vertical);
    add_number(z, "dw", c->change_z.roll_rate);
    add_number(z, "de", c->energy_loss_z);
    return o;
}

static cJSON *impact_json(const analysis *a, int i)
{
    const rs_measured_impact *m = &a->impact[i];
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "impact", i + 1);
    cJSON_AddNumberToObject(o, "window_start", m->window.start);
    cJSON_AddNumberToObject(o, "window_end", m->window.end);
    cJSON_AddNumberToObject(o, "pre_time", m->pre_time);
    cJSON_AddNumberToObject(o, "post_time", m->post_time);
    add_number(o, "peak_vertical_force_w", m->peak_vertical_force);
    add_number(o, "peak_ground_force_w", m->peak_ground_force);
    add_measured(o, "vy_i", m->before.ground);
    add_measured(o, "vz_i", m->before.vertical);
    add_measured(o, "w_i", m->before.roll_rate);
    add_measured(o, "vy_f", m->after.ground);
    add_measured(o, "vz_f", m->after.vertical);
    add_measured(o, "w_f", m->after.roll_rate);
    add_measured(o, "dvy", m->change.ground);
    add_measured(o, "dvz", m->change.vertical);
    add_measured(o, "dw", m->change.roll_rate);
    if (m->has_energy) {
        add_measured(o, "energy_before", m->energy_before);
        add_measured(o, "energy_after", m->energy_after);
        add_measured(o, "de", m->energy_loss);
        add_measured(o, "de_fraction", m->energy_loss_fraction);
    }
    cJSON_AddBoolToObject(o, "neighbour_in_stencils", a->crowded[i]);
    if (a->sim) cJSON_AddItemToObject(o, "simulated", comparison_json(a, i));
    return o;
}

static cJSON *sampling_json(const analysis *a)
{
    const rs_motion_series *s = &a->series;
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "samples", s->count);
    cJSON_AddNumberToObject(o, "period", s->sampling.period);
    cJSON_AddBoolToObject(o, "planar", a->report.planar);
    if (a->report.fps > 0.0) {
        cJSON_AddNumberToObject(o, "fps", a->report.fps);
        cJSON_AddNumberToObject(o, "frame_shift", a->report.frame_shift);
    }
    cJSON_AddNumberToObject(o, "event_rows_left_out", a->report.event_rows);
    cJSON_AddNumberToObject(o, "missing_rows_left_out", a->report.missing_rows);
    cJSON_AddNumberToObject(o, "gaps", s->sampling.gap_count);
    cJSON_AddNumberToObject(o, "missing_samples", s->sampling.missing_count);
    cJSON_AddNumberToObject(o, "uneven_intervals", s->sampling.uneven_count);
    cJSON *breaks = cJSON_AddArrayToObject(o, "breaks");
    for (int i = 0; i < s->break_count; i++) {
        cJSON *b = cJSON_CreateObject();
        cJSON_AddNumberToObject(b, "from", s->breaks[i].from);
        cJSON_AddNumberToObject(b, "to", s->breaks[i].to);
        cJSON_AddNumberToObject(b, "missing", s->breaks[i].missing);
        cJSON_AddItemToArray(breaks, b);
    }
    cJSON_AddNumberToObject(o, "roll_unwrap_jumps", a->report.roll_jumps);
    cJSON_AddNumberToObject(o, "yaw_unwrap_jumps", a->report.yaw_jumps);
    return o;
}

static void print_json(FILE *out, const analysis *a)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "file", a->path);
    cJSON_AddStringToObject(o, "units", "SI");
    cJSON_AddItemToObject(o, "sampling", sampling_json(a));
    cJSON_AddNumberToObject(o, "step", a->series.step);
    cJSON_AddNumberToObject(o, "position_uncertainty", a->def.position_uncertainty);
    cJSON_AddNumberToObject(o, "angle_uncertainty", a->def.angle_uncertainty);
    cJSON_AddStringToObject(o, "windows", a->detected ? "detected" : "given");
    cJSON_AddNumberToObject(o, "force_threshold", a->def.force_threshold);
    if (a->def.body.mass > 0.0) {
        cJSON_AddNumberToObject(o, "mass", a->def.body.mass);
        cJSON *k = cJSON_AddArrayToObject(o, "gyration");
        for (int i = 0; i < 3; i++)
            cJSON_AddItemToArray(k, cJSON_CreateNumber(a->def.body.gyration[i]));
    }
    cJSON_AddNumberToObject(o, "windows_found", a->window_count);
    cJSON *skipped = cJSON_AddArrayToObject(o, "windows_not_measured");
    for (int i = 0; i < a->skipped_count && i < 4; i++)
        cJSON_AddItemToArray(skipped, cJSON_CreateString(a->skipped[i]));
    cJSON *impacts = cJSON_AddArrayToObject(o, "impacts");
    for (int i = 0; i < a->impact_count; i++) cJSON_AddItemToArray(impacts, impact_json(a, i));
    char *text = cJSON_Print(o);
    fprintf(out, "%s\n", text);
    free(text);
    cJSON_Delete(o);
}

/* ---- the series file ------------------------------------------------------------------- */

static void series_header(FILE *f, rs_unit_system u)
{
    const char *v = unit_of(RS_DIM_SPEED, u), *w = unit_of(RS_DIM_ANGULAR_RATE, u);
    const char *acc = unit_of(RS_DIM_ACCELERATION, u), *e = unit_of(RS_DIM_ENERGY, u);
    const rs_csv_heading columns[] = {
        {"t", "s"},              {"vy", v},                   {"vy_unc", v},
        {"vxy", v},              {"vxy_unc", v},              {"vz", v},
        {"vz_unc", v},           {"roll_rate", w},            {"roll_rate_unc", w},
        {"pitch_rate", w},       {"pitch_rate_unc", w},       {"yaw_rate", w},
        {"yaw_rate_unc", w},     {"ay", acc},                 {"ay_unc", acc},
        {"az", acc},             {"az_unc", acc},             {"fy_w", "1"},
        {"fy_unc_w", "1"},       {"fz_w", "1"},               {"fz_unc_w", "1"},
        {"ke", e},               {"ke_unc", e}};
    rs_csv_write_headings(f, columns, sizeof columns / sizeof columns[0]);
}

static void series_row(FILE *f, const rs_motion_estimate *e, rs_unit_system u)
{
    fprintf(f, "%.6f", e->time);
    csv_measured(f, e->ground_velocity, RS_DIM_SPEED, u);
    csv_measured(f, e->horizontal_speed, RS_DIM_SPEED, u);
    csv_measured(f, e->vertical_velocity, RS_DIM_SPEED, u);
    for (int r = 0; r < 3; r++) csv_measured(f, e->rate[r], RS_DIM_ANGULAR_RATE, u);
    if (e->has_acceleration) {
        csv_measured(f, e->ground_acceleration, RS_DIM_ACCELERATION, u);
        csv_measured(f, e->vertical_acceleration, RS_DIM_ACCELERATION, u);
        fprintf(f, ",%.6g,%.6g,%.6g,%.6g", e->ground_force.value, e->ground_force.uncertainty,
                e->vertical_force.value, e->vertical_force.uncertainty);
    } else {
        fprintf(f, ",,,,,,,,");
    }
    if (e->has_energy) csv_measured(f, e->kinetic_energy, RS_DIM_ENERGY, u);
    else fprintf(f, ",,");
    fprintf(f, "\n");
}

static int write_series(const char *path, const analysis *a, FILE *err)
{
    rs_atomic_file file;
    char message[RS_ATOMIC_PATH_MAX + 128];
    if (rs_atomic_open(&file, path, message, sizeof message) != 0) {
        fprintf(err, "rollsim analyze: --series %s\n", message);
        return -1;
    }
    series_header(file.stream, a->units);
    for (int i = 0; i < a->series.count; i++)
        if (a->series.estimates[i].has_velocity)
            series_row(file.stream, &a->series.estimates[i], a->units);
    if (rs_atomic_commit(&file, message, sizeof message) != 0) {
        fprintf(err, "rollsim analyze: --series %s\n", message);
        return -1;
    }
    return 0;
}

/* ---- the command ----------------------------------------------------------------------- */

static int read_options(rs_option_set *set, analysis *a, column_spec *columns, FILE *err)
{
    if (set->positional_count != 1) {
        fprintf(err, "rollsim analyze: %s; see 'rollsim help analyze'\n",
                set->positional_count ? "give one trajectory file" : "which trajectory file?");
        return -1;
    }
    a->path = set->positional[0];
    if (rs_option_is_set(set, "json") && rs_option_is_set(set, "csv")) {
        fprintf(err, "rollsim analyze: give --json or --csv, not both\n");
        return -1;
    }
    if (rs_option_is_set(set, "impact") && rs_option_is_set(set, "force-threshold")) {
        fprintf(err, "rollsim analyze: --force-threshold detects impacts; --impact gives them: "
                     "not both\n");
        return -1;
    }
    if (rs_read_unit_system(set, &a->units, err) != 0) return -1;
    if (read_column_spec(set, columns, err) != 0) return -1;
    a->fps = rs_option_is_set(set, "fps") ? rs_option(set, "fps")->value : 0.0;
    if (rs_option_is_set(set, "fps") && !(a->fps > 0.0)) {
        fprintf(err, "rollsim analyze: --fps %g: the video's frame rate must be > 0 frames per "
                     "second (30, 25, 29.97, ...)\n", a->fps);
        return -1;
    }
    return read_motion_def(set, &a->def, a->body_source, sizeof a->body_source, err);
}

static int load_series(analysis *a, const column_spec *columns, FILE *err)
{
    rs_pose_sample *samples;
    int count;
    char message[768];
    if (read_trajectory(a->path, columns, &samples, &count, &a->report, message,
                        sizeof message) != 0) {
        fprintf(err, "rollsim analyze: %s\n", message);
        return -1;
    }
    if (a->fps > 0.0) {
        a->report.fps = a->fps;
        if (rs_snap_to_frames(samples, count, a->fps, &a->report.frame_shift, message,
                              sizeof message) != 0) {
            fprintf(err, "rollsim analyze: %s: --fps: %s\n", a->path, message);
            free(samples);
            return -1;
        }
    }
    unwrap_angles(samples, count, &a->report);
    int status = rs_analyze_motion(samples, count, &a->def, &a->series, message, sizeof message);
    free(samples);
    if (status != 0) fprintf(err, "rollsim analyze: %s: %s\n", a->path, message);
    return status;
}

static int find_impacts(const rs_option_set *set, analysis *a, FILE *err)
{
    rs_impact_window windows[MAX_IMPACTS];
    int count;
    a->detected = !rs_option_is_set(set, "impact");
    if (a->detected) {
        a->window_count = rs_find_impact_windows(&a->series, a->def.force_threshold, windows,
                                                 MAX_IMPACTS);
        count = a->window_count < MAX_IMPACTS ? a->window_count : MAX_IMPACTS;
    } else if ((count = read_impact_windows(set, windows, err)) < 0) {
        return RS_EXIT_USAGE;
    } else {
        a->window_count = count;
    }
    return measure_impacts(a, windows, count, err) == 0 ? RS_EXIT_OK : RS_EXIT_FAILURE;
}

static int run_analysis(const rs_option_set *set, analysis *a, FILE *out, FILE *err)
{
    int status = find_impacts(set, a, err);
    if (status != RS_EXIT_OK) return status;
    mark_crowded(a);
    if (rs_option_is_set(set, "compare")) {
        char message[768];
        a->sim = malloc(sizeof *a->sim);
        if (!a->sim || read_simulated_impacts(rs_option(set, "compare")->text, a->sim, message,
                                              sizeof message) != 0) {
            fprintf(err, "rollsim analyze: --compare: %s\n", a->sim ? message : "out of memory");
            return RS_EXIT_FAILURE;
        }
        compare_impacts(a);
    }
    if (rs_option_is_set(set, "series") && rs_cli_primary() &&
        write_series(rs_option(set, "series")->text, a, err) != 0)
        return RS_EXIT_FAILURE;
    if (rs_option_is_set(set, "json")) print_json(out, a);
    else if (rs_option_is_set(set, "csv")) print_csv(out, a);
    else print_text(out, a);
    return RS_EXIT_OK;
}

int rs_cmd_analyze(int argc, char **argv, FILE *out, FILE *err)
{
    rs_option_value values[ANALYZE_OPTION_COUNT];
    rs_option_set set = {"analyze", analyze_options, ANALYZE_OPTION_COUNT, values, {0}, 0};
    if (rs_parse_options(&set, argc, argv, err) != 0) return RS_EXIT_USAGE;
    analysis *a = calloc(1, sizeof *a);
    column_spec *columns = calloc(1, sizeof *columns);
    int status = RS_EXIT_OK;
    if (!a || !columns) {
        fprintf(err, "rollsim analyze: out of memory\n");
        status = RS_EXIT_FAILURE;
    } else if (read_options(&set, a, columns, err) != 0) {
        status = RS_EXIT_USAGE;
    } else if (load_series(a, columns, err) != 0) {
        status = RS_EXIT_FAILURE;
    } else {
        status = run_analysis(&set, a, out, err);
    }
    if (a) {
        rs_motion_series_free(&a->series);
        free(a->sim);
    }
    free(a);
    free(columns);
    return status;
}
