/* Reading measured impacts from a CSV laid out like tests/data/impacts-2008-01-0178.csv:
 * one impact per row, the unit in each column name's last word (vy_i_mph, w_i_degps, r_min_in,
 * dt_s, weight_lb, video_de_ftlb) or, as rollsim writes its CSVs, in a units row under names
 * without one (vy_i over mph; tools/csv_cells.h). Columns may come in any order and in other
 * units (vy_i_mps, r_min_m, mass_kg). */
#ifndef ROLLSIM_TOOLS_IMPACT_TABLE_H
#define ROLLSIM_TOOLS_IMPACT_TABLE_H

#include <stdbool.h>
#include <stddef.h>

#include "sim/impact.h"

typedef struct rs_impact_row {
    int line;                                   /* line in the file */
    char label[32];                             /* the impact column, or the row number */
    char part[64];                              /* the part column, if any */
    rs_impact_body body;
    rs_roll_plane_velocity before, before_unc;
    double duration;
    double phi_min, phi_max, r_min, r_max;
    rs_roll_plane_velocity video_change, video_change_unc;
    bool has_video_energy;
    double video_energy_loss, video_energy_loss_unc;
    bool has_model;                             /* the model_* columns are all there */
    double model_restitution, model_impulse_ratio;
    rs_roll_plane_velocity model_change;
    double model_energy_loss;
} rs_impact_row;

/* Reads every row. 0 and *rows (free() it) on success; -1 with a message naming the file, the
 * line and the column on failure. */
int rs_read_impact_table(const char *path, rs_impact_row **rows, int *count,
                         char *err, size_t errlen);

#endif
