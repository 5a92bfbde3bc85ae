/* A CSV file as rows of text cells, read with libcsv (strict): what impact tables, trajectories
 * and the files rollsim plot draws are read into before their numbers are. */
#ifndef ROLLSIM_TOOLS_CSV_CELLS_H
#define ROLLSIM_TOOLS_CSV_CELLS_H

#include <stddef.h>

#include "sim/base/units.h"

typedef struct rs_csv_cells {
    char ***cells;             /* cells[row][column]; row 0 the header; an empty cell NULL */
    int *widths;               /* columns in each row */
    int rows;
} rs_csv_cells;

/* Reads the whole file into *cells (zeroed first). 0; or -1 with *cells empty and err one of
 * "PATH: cannot open: REASON", "PATH: is a FIFO; expected a regular
 * file", "PATH: N bytes is larger than RS_MAX_CSV_BYTES ...", "PATH: line N: malformed CSV: REASON", "PATH: out of memory".
 * A file without rows is read (rows 0): what a caller needs beyond that it checks itself. */
int rs_csv_read(const char *path, rs_csv_cells *cells, char *err, size_t errlen);
/* The same with the cells separated by `delimiter` (',', ';' or '\t'). */
int rs_csv_read_delimited(const char *path, char delimiter, rs_csv_cells *cells, char *err,
                          size_t errlen);
/* The delimiter a spreadsheet or video-tracking tool used, from the first line of the file that
 * holds one: a tab if it has tabs, else ';' if it has semicolons, else ','. ',' for a file that
 * cannot be read (rs_csv_read_delimited then says why). */
char rs_csv_sniff_delimiter(const char *path);
/* Turns the decimal commas of cells from row `first_row` on into points ("0,033" -> "0.033"):
 * what a file separated by ';' or tabs in a decimal-comma locale holds. Only cells that are a
 * number with one comma and no point are changed. Returns how many. */
int rs_csv_decimal_commas(rs_csv_cells *cells, int first_row);
/* Frees what rs_csv_read gave and empties *cells; again, or on an empty one, does nothing. */
void rs_csv_free(rs_csv_cells *cells);

/* The cell's text; NULL when it is empty or the row or column is absent. */
const char *rs_csv_text(const rs_csv_cells *cells, int row, int column);
/* The column whose header (row 0) is exactly name, or -1. */
int rs_csv_column(const rs_csv_cells *cells, const char *name);

/* The finite number in a cell, times scale: 0; or -1 with err "PATH: line N: column 'NAME':
 * 'TEXT' is not a finite number" (path names the file in the message). */
int rs_csv_number(const rs_csv_cells *cells, const char *path, int row, int column, double scale,
                  double *value, char *err, size_t errlen);

/* The SI scale of a column name's unit word (mph, mps, kmh, fps, degps, radps, deg, rad, in, ft,
 * m, cm, mm, lb, kg, N, s, ms, ftlb, J) when it is of dimension dim: 0, or -1. */
int rs_csv_unit_scale(const char *word, rs_dimension dim, double *scale);
/* The column "base_UNIT" whose unit word is of dimension dim, its SI scale in *scale; for
 * RS_DIM_NONE the column called exactly base (scale 1). -1 if there is none. */
int rs_csv_unit_column(const rs_csv_cells *cells, const char *base, rs_dimension dim,
                       double *scale);

#endif
