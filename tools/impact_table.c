#include "tools/impact_table.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim/base/units.h"
#include "tools/csv_cells.h"

typedef struct row_reader {
    const char *path;
    const rs_csv_cells *t;
    int row;
    char *err;
    size_t errlen;
    int failed;
} row_reader;

/* The number in column base (its unit in the units row, or base_UNIT) of this row, in SI. A missing required column or a cell that
 * is not a finite number fails the reader with a message; an optional missing column gives NAN. */
static double cell(row_reader *rd, const char *base, rs_dimension dim, bool required)
{
    if (rd->failed) return NAN;
    double scale;
    int c = rs_csv_unit_column(rd->t, base, dim, &scale);
    if (c < 0) {
        if (required) {
            snprintf(rd->err, rd->errlen, "%s: line 1: no column '%s' with %s %s unit (e.g. %s) "
                     "in the units row, or '%s_UNIT'", rd->path, base, rs_dimension_article(dim),
                     rs_dimension_name(dim), rs_dimension_units(dim), base);
            rd->failed = 1;
        }
        return NAN;
    }
    if (!rs_csv_text(rd->t, rd->row, c) && !required) return NAN;
    double v;
    if (rs_csv_number(rd->t, rd->path, rd->row, c, scale, &v, rd->err, rd->errlen) != 0) {
        rd->failed = 1;
        return NAN;
    }
    return v;
}

static void text_cell(row_reader *rd, const char *base, char *out, size_t size, const char *fallback)
{
    double unused;
    int c = rs_csv_unit_column(rd->t, base, RS_DIM_NONE, &unused);
    const char *text = rs_csv_text(rd->t, rd->row, c);
    snprintf(out, size, "%s", text ? text : fallback);
}

static rs_roll_plane_velocity velocity_cells(row_reader *rd, const char *vy, const char *vz,
                                             const char *w, bool required)
{
    rs_roll_plane_velocity v;
    v.ground = cell(rd, vy, RS_DIM_SPEED, required);
    v.vertical = cell(rd, vz, RS_DIM_SPEED, required);
    v.roll_rate = cell(rd, w, RS_DIM_ANGULAR_RATE, required);
    return v;
}

static double body_mass(row_reader *rd)
{
    double scale;
    if (rs_csv_unit_column(rd->t, "mass", RS_DIM_MASS, &scale) >= 0)
        return cell(rd, "mass", RS_DIM_MASS, true);
    return cell(rd, "weight", RS_DIM_FORCE, true) / RS_STANDARD_GRAVITY;
}

static void read_row(row_reader *rd, rs_impact_row *row)
{
    char number[16];
    snprintf(number, sizeof number, "%d", rd->row);
    *row = (rs_impact_row){.line = rs_csv_line(rd->t, rd->row)};
    text_cell(rd, "impact", row->label, sizeof row->label, number);
    text_cell(rd, "part", row->part, sizeof row->part, "");
    row->body.mass = body_mass(rd);
    row->body.roll_gyration = cell(rd, "k_roll", RS_DIM_LENGTH, true);
    row->before = velocity_cells(rd, "vy_i", "vz_i", "w_i", true);
    row->before_unc = velocity_cells(rd, "vy_i_unc", "vz_i_unc", "w_i_unc", false);
    row->duration = cell(rd, "dt", RS_DIM_TIME, true);
    row->phi_min = cell(rd, "phi_min", RS_DIM_ANGLE, true);
    row->phi_max = cell(rd, "phi_max", RS_DIM_ANGLE, true);
    row->r_min = cell(rd, "r_min", RS_DIM_LENGTH, true);
    row->r_max = cell(rd, "r_max", RS_DIM_LENGTH, true);
    row->video_change = velocity_cells(rd, "video_dvy", "video_dvz", "video_dw", true);
    row->video_change_unc = velocity_cells(rd, "dvy_unc", "dvz_unc", "dw_unc", true);
    row->video_energy_loss = cell(rd, "video_de", RS_DIM_ENERGY, false);
    row->video_energy_loss_unc = cell(rd, "video_de_unc", RS_DIM_ENERGY, false);
    row->has_video_energy = isfinite(row->video_energy_loss);
    row->model_restitution = cell(rd, "model_e", RS_DIM_NONE, false);
    row->model_impulse_ratio = cell(rd, "model_mu", RS_DIM_NONE, false);
    row->model_change = velocity_cells(rd, "model_dvy", "model_dvz", "model_dw", false);
    row->model_energy_loss = cell(rd, "model_de", RS_DIM_ENERGY, false);
    row->has_model = isfinite(row->model_restitution) && isfinite(row->model_impulse_ratio) &&
                     isfinite(row->model_change.ground) && isfinite(row->model_change.vertical) &&
                     isfinite(row->model_change.roll_rate);
    if (!rd->failed && (row->phi_min > row->phi_max || row->r_min > row->r_max)) {
        snprintf(rd->err, rd->errlen, "%s: line %d: phi_min > phi_max or r_min > r_max",
                 rd->path, row->line);
        rd->failed = 1;
    }
}

int rs_read_impact_table(const char *path, rs_impact_row **rows, int *count,
                         char *err, size_t errlen)
{
    rs_csv_cells t;
    int status = rs_csv_read(path, &t, err, errlen);
    if (status == 0 && t.rows < 2) {
        snprintf(err, errlen, "%s: expected a header line and at least one impact", path);
        status = -1;
    }
    rs_impact_row *out = NULL;
    if (status == 0) {
        out = calloc((size_t)(t.rows - 1), sizeof *out);
        if (!out) { snprintf(err, errlen, "%s: out of memory", path); status = -1; }
    }
    row_reader rd = {path, &t, 0, err, errlen, 0};
    for (int r = 1; status == 0 && r < t.rows; r++) {
        rd.row = r;
        read_row(&rd, &out[r - 1]);
        if (rd.failed) status = -1;
    }
    int impacts = t.rows - 1;
    rs_csv_free(&t);
    if (status != 0) {
        free(out);
        return -1;
    }
    *rows = out;
    *count = impacts;
    return 0;
}
