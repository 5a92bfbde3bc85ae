/* A CSV file as rows of text cells, read with libcsv (strict): what impact tables, trajectories
 * and the files rollsim plot draws are read into before their numbers are. */
#ifndef ROLLSIM_TOOLS_CSV_CELLS_H
#define ROLLSIM_TOOLS_CSV_CELLS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "sim/base/units.h"

/* The CSVs rollsim writes name their columns without a unit ("x", "vy_i", "roll_rate"), the
 * same names under --units si and us, and state the units once, in a second header row, as
 * video-tracking tools (Tracker) do: row 1 the names, row 2 the units ("s", "m" or "ft",
 * "m/s" or "mph", "deg/s", "N s", "%"), "1" for a dimensionless number and empty for text.
 * pandas: pd.read_csv(path, skiprows=[1]). Files of older rollsim, and other tools, may name
 * the unit in the column instead ("x_ft", "vy_i_mph"): both are read. */
typedef struct rs_csv_cells {
    char ***cells;             /* cells[row][column]; row 0 the header; an empty cell NULL */
    int *widths;               /* columns in each row */
    int rows;
    char **units;              /* the units row under the header, taken out of the rows (row 1
                                  is the first row of data); units[c] NULL when empty; NULL
                                  when the file has none */
    int units_width;
    int lines_above;           /* file lines above row 0 a reader left out (a title line) */
} rs_csv_cells;

/* A column of a CSV rollsim writes: its name and its unit as the units row states it. */
typedef struct rs_csv_heading {
    const char *name;
    const char *unit;          /* "m", "ft", ...; "1" dimensionless; "" text */
} rs_csv_heading;

/* The two header rows: the names, then the units, each ending in a newline. */
void rs_csv_write_headings(FILE *out, const rs_csv_heading *columns, int count);
/* The same, the columns of several lists in order (count[i] of list[i]). */
void rs_csv_write_heading_lists(FILE *out, const rs_csv_heading *const *lists,
                                const int *counts, int list_count);

/* Reads the whole file into *cells (zeroed first), its units row, when row 1 is one, into
 * cells->units (rs_csv_take_units_row). 0; or -1 with *cells empty and err one of
 * "PATH: cannot open: REASON", "PATH: is a FIFO; expected a regular
 * file", "PATH: N bytes is larger than RS_MAX_CSV_BYTES ...", "PATH: line N: malformed CSV: REASON", "PATH: out of memory".
 * A file without rows is read (rows 0): what a caller needs beyond that it checks itself. */
int rs_csv_read(const char *path, rs_csv_cells *cells, char *err, size_t errlen);
/* The same with the cells separated by `delimiter` (',', ';' or '\t'), every row kept as read
 * (no units row taken out). */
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
/* Whether a cell names a unit: a unit symbol of any dimension (units.h), bracketed or not
 * ("s", "[s]", "(deg)", "°"), "N s" or "lbf s" (an impulse), "%" or "1". */
bool rs_csv_is_unit_cell(const char *cell);
/* The unit symbol of a cell, without brackets, "°" and "degrees" as "deg", in buffer. */
const char *rs_csv_unit_symbol(const char *cell, char *buffer, size_t size);
/* When row 1 is a units row (its cells not empty all unit cells, at least one a unit symbol),
 * moves it into cells->units: 1; else 0 (also when there is a units row already). */
int rs_csv_take_units_row(rs_csv_cells *cells);
/* The unit the units row gives the column, or NULL. */
const char *rs_csv_unit(const rs_csv_cells *cells, int column);
/* The file line of a row (row 0 the header). */
int rs_csv_line(const rs_csv_cells *cells, int row);
/* The file line of the units row (rs_csv_line(cells, 0) + 1). */
int rs_csv_units_line(const rs_csv_cells *cells);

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
/* The column of the quantity `base` in a unit of dimension dim, its SI scale in *scale: the
 * column called base whose units row gives it such a unit, or (older files) the column
 * "base_UNIT" whose unit word is one; for RS_DIM_NONE the column called exactly base (scale
 * 1). -1 if there is none. */
int rs_csv_unit_column(const rs_csv_cells *cells, const char *base, rs_dimension dim,
                       double *scale);
/* The same for an impulse: base with the unit "N s" or "lbf s" (any force unit times s), or
 * base_Ns, base_lbfs. */
int rs_csv_impulse_column(const rs_csv_cells *cells, const char *base, double *scale);

#endif
