/* The CSV readers: the cells reader (tools/csv_cells.c, under calibrate's targets and analyze),
 * the impact table (fit-impact --csv), plot's tables, and `rollsim analyze` on the file. The
 * input is written to a temporary file, as the readers take paths. */
#include "tests/fuzz/fuzz_input.h"

#include <stdio.h>
#include <unistd.h>

#include "tools/cli.h"
#include "tools/csv_cells.h"
#include "tools/impact_table.h"
#include "tools/plot_internal.h"

static char g_path[64];
static FILE *g_sink;

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    /* In memory (tmpfs) where there is one: on ext4, rewriting the file each input made it
     * flush on close, most of the target's time. */
    snprintf(g_path, sizeof g_path, "%s/rollsim-fuzz-csv-XXXXXX",
             access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp");
    int fd = mkstemp(g_path);
    g_sink = fopen("/dev/null", "w");
    if (fd < 0 || g_sink == NULL) abort();   /* the fuzzer's own setup */
    close(fd);
    return 0;
}

static void read_cells(void)
{
    rs_csv_cells cells;
    char err[512];
    if (rs_csv_read(g_path, &cells, err, sizeof err) != 0) return;
    double scale;
    rs_csv_unit_column(&cells, "vy", RS_DIM_SPEED, &scale);
    for (int r = 1; r < cells.rows && r < 64; r++)
        for (int c = 0; c < cells.widths[r] && c < cells.widths[0]; c++) {
            double value;
            rs_csv_number(&cells, g_path, r, c, 1.0, &value, err, sizeof err);
        }
    rs_csv_free(&cells);
}

static void read_tables(void)
{
    char err[512];
    rs_impact_row *rows = NULL;
    int count = 0;
    if (rs_read_impact_table(g_path, &rows, &count, err, sizeof err) == 0) free(rows);
    rs_plot_table *table = calloc(1, sizeof *table);
    if (table != NULL && rs_plot_table_read(g_path, table, err, sizeof err) == 0) {
        double *values = calloc((size_t)table->rows + 1, sizeof *values);
        if (values != NULL) {
            rs_plot_table_numbers(table, "x", RS_PQ_DISTANCE, true, values, err, sizeof err);
            rs_plot_table_numbers(table, "t", RS_PQ_TIME, false, values, err, sizeof err);
        }
        free(values);
        rs_plot_table_free(table);
    }
    free(table);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > FUZZ_MAX_INPUT) return 0;
    FILE *f = fopen(g_path, "wb");
    if (f == NULL) return 0;
    fwrite(data, 1, size, f);
    fclose(f);
    read_cells();
    read_tables();
    char *argv[] = {g_path, "--step", "40ms", NULL};   /* what follows "rollsim analyze" */
    rs_cmd_analyze(3, argv, g_sink, g_sink);
    return 0;
}
