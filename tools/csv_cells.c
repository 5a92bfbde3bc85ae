#include "tools/csv_cells.h"

#include <csv.h>
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim/base/domain.h"
#include "sim/base/error.h"
#include "sim/base/input_file.h"

/* The rows so far and the row being read, as libcsv hands the fields over. */
typedef struct cells_builder {
    rs_csv_cells *cells;
    int row_capacity;
    char **current;
    int current_width, current_capacity;
    bool out_of_memory;
} cells_builder;

static void on_field(void *text, size_t length, void *data)
{
    cells_builder *b = data;
    if (b->out_of_memory) return;
    if (b->current_width == b->current_capacity) {
        int capacity = b->current_capacity ? 2 * b->current_capacity : 16;
        char **grown = realloc(b->current, (size_t)capacity * sizeof *grown);
        if (!grown) { b->out_of_memory = true; return; }
        b->current = grown;
        b->current_capacity = capacity;
    }
    char *copy = NULL;   /* an empty cell stays NULL (CSV_EMPTY_IS_NULL) */
    if (text) {
        copy = malloc(length + 1);
        if (!copy) { b->out_of_memory = true; return; }
        memcpy(copy, text, length);
        copy[length] = '\0';
    }
    b->current[b->current_width++] = copy;
}

static void on_row_end(int terminator, void *data)
{
    (void)terminator;
    cells_builder *b = data;
    rs_csv_cells *t = b->cells;
    if (b->out_of_memory) return;
    if (t->rows == b->row_capacity) {
        int capacity = b->row_capacity ? 2 * b->row_capacity : 256;
        char ***grown_cells = realloc(t->cells, (size_t)capacity * sizeof *grown_cells);
        if (grown_cells) t->cells = grown_cells;
        int *grown_widths = realloc(t->widths, (size_t)capacity * sizeof *grown_widths);
        if (grown_widths) t->widths = grown_widths;
        if (!grown_cells || !grown_widths) { b->out_of_memory = true; return; }
        b->row_capacity = capacity;
    }
    t->cells[t->rows] = b->current;
    t->widths[t->rows++] = b->current_width;
    b->current = NULL;
    b->current_width = b->current_capacity = 0;
}

int rs_csv_read(const char *path, rs_csv_cells *cells, char *err, size_t errlen)
{
    if (rs_csv_read_delimited(path, ',', cells, err, errlen) != 0) return -1;
    rs_csv_take_units_row(cells);
    return 0;
}

int rs_csv_read_delimited(const char *path, char delimiter, rs_csv_cells *cells, char *err,
                          size_t errlen)
{
    *cells = (rs_csv_cells){0};
    FILE *file = rs_open_regular_file(path, RS_MAX_CSV_BYTES, "RS_MAX_CSV_BYTES", err, errlen);
    if (!file) return -1;
    cells_builder b = {.cells = cells};
    struct csv_parser parser;
    csv_init(&parser, CSV_STRICT | CSV_APPEND_NULL | CSV_EMPTY_IS_NULL);
    csv_set_delim(&parser, (unsigned char)delimiter);
    char buffer[8192];
    size_t n;
    int status = 0;
    while (status == 0 && (n = fread(buffer, 1, sizeof buffer, file)) > 0)
        if (csv_parse(&parser, buffer, n, on_field, on_row_end, &b) != n) status = -1;
    if (status == 0 && csv_fini(&parser, on_field, on_row_end, &b) != 0) status = -1;
    if (status != 0)
        rs_error(err, errlen, "%s: line %d: malformed CSV: %s", path, cells->rows + 1,
                 csv_strerror(csv_error(&parser)));
    csv_free(&parser);
    fclose(file);
    for (int c = 0; c < b.current_width; c++) free(b.current[c]);
    free(b.current);
    if (status == 0 && b.out_of_memory) status = rs_error(err, errlen, "%s: out of memory", path);
    if (status != 0) rs_csv_free(cells);
    return status;
}

char rs_csv_sniff_delimiter(const char *path)
{
    /* Opened as the reader will open it: a FIFO or device is not read here (the reader then
     * refuses it with its reason), so sniffing never blocks. */
    char ignored[256];
    FILE *file = rs_open_regular_file(path, RS_MAX_CSV_BYTES, "RS_MAX_CSV_BYTES", ignored,
                                      sizeof ignored);
    if (!file) return ',';
    char line[4096];
    char found = ',';
    while (fgets(line, sizeof line, file)) {
        if (strchr(line, '\t')) { found = '\t'; break; }
        if (strchr(line, ';')) { found = ';'; break; }
        if (strchr(line, ',')) break;
    }
    fclose(file);
    return found;
}

/* "-0,033", "12,5e-3": a number whose one decimal mark is a comma. */
static bool has_decimal_comma(const char *text)
{
    const char *p = text;
    if (*p == '+' || *p == '-') p++;
    int digits = 0, commas = 0;
    for (; *p && *p != 'e' && *p != 'E'; p++) {
        if (*p >= '0' && *p <= '9') digits++;
        else if (*p == ',') commas++;
        else return false;
    }
    if (digits == 0 || commas != 1) return false;
    if (*p) {
        p++;
        if (*p == '+' || *p == '-') p++;
        if (!*p) return false;
        for (; *p; p++)
            if (*p < '0' || *p > '9') return false;
    }
    return true;
}

int rs_csv_decimal_commas(rs_csv_cells *cells, int first_row)
{
    int changed = 0;
    for (int r = first_row; r < cells->rows; r++)
        for (int c = 0; c < cells->widths[r]; c++) {
            char *text = cells->cells[r][c];
            if (!text || !has_decimal_comma(text)) continue;
            *strchr(text, ',') = '.';
            changed++;
        }
    return changed;
}

void rs_csv_free(rs_csv_cells *cells)
{
    for (int r = 0; r < cells->rows; r++) {
        for (int c = 0; c < cells->widths[r]; c++) free(cells->cells[r][c]);
        free(cells->cells[r]);
    }
    for (int c = 0; c < cells->units_width; c++) free(cells->units[c]);
    free(cells->units);
    free(cells->cells);
    free(cells->widths);
    *cells = (rs_csv_cells){0};
}

/* ---- the units row ------------------------------------------------------------------------ */

static void write_heading_row(FILE *out, const rs_csv_heading *const *lists, const int *counts,
                              int list_count, bool units)
{
    bool first = true;
    for (int l = 0; l < list_count; l++)
        for (int c = 0; c < counts[l]; c++, first = false)
            fprintf(out, "%s%s", first ? "" : ",", units ? lists[l][c].unit : lists[l][c].name);
    fputc('\n', out);
}

void rs_csv_write_heading_lists(FILE *out, const rs_csv_heading *const *lists,
                                const int *counts, int list_count)
{
    write_heading_row(out, lists, counts, list_count, false);
    write_heading_row(out, lists, counts, list_count, true);
}

void rs_csv_write_headings(FILE *out, const rs_csv_heading *columns, int count)
{
    rs_csv_write_heading_lists(out, &columns, &count, 1);
}

const char *rs_csv_unit_symbol(const char *cell, char *buffer, size_t size)
{
    size_t n = strlen(cell);
    if (n >= 2 && ((cell[0] == '[' && cell[n - 1] == ']') || (cell[0] == '(' && cell[n - 1] == ')')))
        snprintf(buffer, size, "%.*s", (int)(n - 2), cell + 1);
    else
        snprintf(buffer, size, "%s", cell);
    if (strcmp(buffer, "\xc2\xb0") == 0 || strcmp(buffer, "degrees") == 0)
        snprintf(buffer, size, "deg");
    return buffer;
}

/* A symbol of a unit of some dimension. */
static bool is_unit_symbol(const char *symbol)
{
    double scale;
    for (int d = RS_DIM_NONE + 1; d < RS_DIM_COUNT; d++)
        if (rs_unit_scale(symbol, (rs_dimension)d, &scale) == 0) return true;
    return false;
}

/* "N s", "lbf s": an impulse, its SI scale. */
static int impulse_scale(const char *symbol, double *scale)
{
    char force[32];
    size_t n = strlen(symbol);
    if (n < 3 || n - 2 >= sizeof force || strcmp(symbol + n - 2, " s") != 0) return -1;
    snprintf(force, sizeof force, "%.*s", (int)(n - 2), symbol);
    return rs_unit_scale(force, RS_DIM_FORCE, scale);
}

/* A cell of a units row; *dimensional set when it names a unit, not "1" or "%". */
static bool unit_cell(const char *cell, bool *dimensional)
{
    char symbol[32];
    double scale;
    rs_csv_unit_symbol(cell, symbol, sizeof symbol);
    *dimensional = is_unit_symbol(symbol) || impulse_scale(symbol, &scale) == 0;
    return *dimensional || strcmp(symbol, "1") == 0 || strcmp(symbol, "%") == 0;
}

bool rs_csv_is_unit_cell(const char *cell)
{
    bool dimensional;
    return unit_cell(cell, &dimensional);
}

int rs_csv_take_units_row(rs_csv_cells *cells)
{
    if (cells->units || cells->rows < 2) return 0;
    int dimensional = 0;
    for (int c = 0; c < cells->widths[1]; c++) {
        bool named;
        if (!cells->cells[1][c]) continue;
        if (!unit_cell(cells->cells[1][c], &named)) return 0;
        dimensional += named;
    }
    if (dimensional == 0) return 0;
    cells->units = cells->cells[1];
    cells->units_width = cells->widths[1];
    memmove(cells->cells + 1, cells->cells + 2, (size_t)(cells->rows - 2) * sizeof *cells->cells);
    memmove(cells->widths + 1, cells->widths + 2, (size_t)(cells->rows - 2) * sizeof *cells->widths);
    cells->rows--;
    return 1;
}

const char *rs_csv_unit(const rs_csv_cells *cells, int column)
{
    return column >= 0 && column < cells->units_width ? cells->units[column] : NULL;
}

int rs_csv_line(const rs_csv_cells *cells, int row)
{
    return row + 1 + cells->lines_above + (row > 0 && cells->units ? 1 : 0);
}

int rs_csv_units_line(const rs_csv_cells *cells) { return rs_csv_line(cells, 0) + 1; }

const char *rs_csv_text(const rs_csv_cells *cells, int row, int column)
{
    if (row < 0 || row >= cells->rows || column < 0 || column >= cells->widths[row]) return NULL;
    return cells->cells[row][column];
}

int rs_csv_column(const rs_csv_cells *cells, const char *name)
{
    if (cells->rows < 1) return -1;
    for (int c = 0; c < cells->widths[0]; c++)
        if (cells->cells[0][c] && strcmp(cells->cells[0][c], name) == 0) return c;
    return -1;
}

/* The unit word that ends a column name, and the symbol it stands for. */
static const struct { const char *word, *symbol; } k_column_units[] = {
    {"mph", "mph"}, {"mps", "m/s"}, {"kmh", "km/h"}, {"fps", "ft/s"},
    {"degps", "deg/s"}, {"radps", "rad/s"}, {"deg", "deg"}, {"rad", "rad"},
    {"in", "in"}, {"ft", "ft"}, {"m", "m"}, {"cm", "cm"}, {"mm", "mm"},
    {"lb", "lb"}, {"kg", "kg"}, {"N", "N"}, {"s", "s"}, {"ms", "ms"},
    {"ftlb", "ft-lb"}, {"J", "J"}, {"g", "g"},
};

int rs_csv_unit_scale(const char *word, rs_dimension dim, double *scale)
{
    for (size_t u = 0; u < sizeof k_column_units / sizeof k_column_units[0]; u++)
        if (strcmp(word, k_column_units[u].word) == 0)
            return rs_unit_scale(k_column_units[u].symbol, dim, scale);
    return -1;
}

/* The column called base whose units row gives a unit the scale function takes. */
static int stated_unit_column(const rs_csv_cells *cells, const char *base, rs_dimension dim,
                              bool impulse, double *scale)
{
    int c = rs_csv_column(cells, base);
    const char *unit = rs_csv_unit(cells, c);
    if (!unit) return -1;
    char symbol[32];
    rs_csv_unit_symbol(unit, symbol, sizeof symbol);
    int status = impulse ? impulse_scale(symbol, scale) : rs_unit_scale(symbol, dim, scale);
    return status == 0 ? c : -1;
}

int rs_csv_impulse_column(const rs_csv_cells *cells, const char *base, double *scale)
{
    int c = stated_unit_column(cells, base, RS_DIM_FORCE, true, scale);
    if (c >= 0) return c;
    static const struct { const char *word, *force; } words[] = {{"Ns", "N"}, {"lbfs", "lbf"}};
    for (size_t w = 0; w < sizeof words / sizeof words[0]; w++) {
        char name[128];
        snprintf(name, sizeof name, "%s_%s", base, words[w].word);
        if ((c = rs_csv_column(cells, name)) >= 0) {
            rs_unit_scale(words[w].force, RS_DIM_FORCE, scale);
            return c;
        }
    }
    return -1;
}

int rs_csv_unit_column(const rs_csv_cells *cells, const char *base, rs_dimension dim,
                       double *scale)
{
    if (cells->rows < 1) return -1;
    int stated = dim == RS_DIM_NONE ? -1 : stated_unit_column(cells, base, dim, false, scale);
    if (stated >= 0) return stated;
    size_t length = strlen(base);
    for (int c = 0; c < cells->widths[0]; c++) {
        const char *name = cells->cells[0][c];
        if (!name || strncmp(name, base, length) != 0) continue;
        if (dim == RS_DIM_NONE) {
            if (name[length] == '\0') {
                *scale = 1.0;
                return c;
            }
            continue;
        }
        if (name[length] == '_' && rs_csv_unit_scale(name + length + 1, dim, scale) == 0)
            return c;
    }
    return -1;
}

int rs_csv_number(const rs_csv_cells *cells, const char *path, int row, int column, double scale,
                  double *value, char *err, size_t errlen)
{
    const char *text = rs_csv_text(cells, row, column);
    char *end = NULL;
    double v = text ? strtod(text, &end) : NAN;
    if (!text || end == text || *end != '\0' || !isfinite(v))
        return rs_error(err, errlen, "%s: line %d: column '%s': '%s' is not a finite number",
                        path, rs_csv_line(cells, row), cells->cells[0][column], text ? text : "");
    *value = v * scale;
    return 0;
}
