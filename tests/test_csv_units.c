/* The CSVs rollsim writes name their columns without units, the same names under --units si
 * and us, and state the units once, in a second header row (tools/csv_cells.h): every CSV of
 * run, export, analyze, sweep, montecarlo and run --robustness is checked both ways; the units
 * row is told from a row of data; and a column is read in the unit its row states, or (older
 * files) its name states. */
#define _XOPEN_SOURCE 700   /* nftw */
#include "tests/test_helpers.h"
#include "tests/read_file.h"
#include "tests/cli_run.h"

#include <ftw.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "tools/csv_cells.h"

#define SCENARIO ROLLSIM_CONFIGS "/scenarios/j2114-ford-suv.yaml"
#define VEHICLE ROLLSIM_CONFIGS "/vehicles/ford-explorer-1998.yaml"

static int remove_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st, (void)flag, (void)ftw;
    return remove(path);
}

static int make_root(void **state)
{
    char *root = calloc(1, 64);
    if (!root) return -1;
    snprintf(root, 64, "/tmp/rollsim-csv-units-XXXXXX");
    if (!mkdtemp(root)) return -1;
    *state = root;
    return 0;
}

static int remove_root(void **state)
{
    nftw(*state, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
    free(*state);
    return 0;
}

static const char *join(const char *root, const char *name, char *out, size_t size)
{
    int n = snprintf(out, size, "%s/%s", root, name);
    assert_true(n > 0 && (size_t)n < size);
    return out;
}

static void succeeds(const char *const *args)
{
    cli_run run = run_cli(args);
    if (run.status != 0) fail_msg("rollsim %s: exit %d: %s", args[0], run.status, run.err);
    free_run(&run);
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

/* ---- the units row ------------------------------------------------------------------------ */

static void read_cells(const char *path, rs_csv_cells *cells)
{
    char message[512];
    if (rs_csv_read(path, cells, message, sizeof message) != 0) fail_msg("%s", message);
}

/* text written to root/name, read as a CSV rollsim reads it. */
static void cells_of(const char *root, const char *name, const char *text, rs_csv_cells *cells)
{
    char path[128];
    write_text(join(root, name, path, sizeof path), text);
    read_cells(path, cells);
}

/* The quantity base in a unit of dim is the column `column`, its SI scale `scale`. */
static void assert_unit_column(const rs_csv_cells *cells, const char *base, rs_dimension dim,
                               int column, double scale)
{
    double found = NAN;
    assert_int_equal(rs_csv_unit_column(cells, base, dim, &found), column);
    assert_close(found, scale, 1e-12 * scale);
}

/* rollsim's own second row ("1" for numbers without a unit, empty for text, "N s", "%") is a
 * units row and leaves the rows; a row of numbers, or of "1"s alone, is data. */
static void test_units_row_is_told_from_data(void **state)
{
    rs_csv_cells cells;
    cells_of(*state, "units.csv",
             "impact,part,pz,de_share,x,r\n1,,lbf s,%,ft,in\n1,roof,200,12.5,3,40\n", &cells);
    assert_non_null(cells.units);
    assert_int_equal(cells.rows, 2);   /* the header and one row of data */
    assert_string_equal(rs_csv_unit(&cells, 2), "lbf s");
    assert_null(rs_csv_unit(&cells, 1));
    assert_string_equal(rs_csv_text(&cells, 1, 1), "roof");
    assert_int_equal(rs_csv_line(&cells, 1), 3);
    assert_unit_column(&cells, "x", RS_DIM_LENGTH, 4, 0.3048);
    assert_unit_column(&cells, "r", RS_DIM_LENGTH, 5, 0.0254);
    double scale;
    assert_int_equal(rs_csv_unit_column(&cells, "x", RS_DIM_SPEED, &scale), -1);
    assert_int_equal(rs_csv_impulse_column(&cells, "pz", &scale), 2);
    assert_close(scale, 4.4482216152605, 1e-9);
    rs_csv_free(&cells);

    cells_of(*state, "data.csv", "t,x,flag\n1,1,1\n2,2,0\n", &cells);
    assert_null(cells.units);
    assert_int_equal(cells.rows, 3);
    assert_int_equal(rs_csv_line(&cells, 1), 2);
    rs_csv_free(&cells);
}

/* An older file's unit in the name reads as the units row does. */
static void test_unit_in_the_name_still_reads(void **state)
{
    rs_csv_cells cells;
    cells_of(*state, "old.csv", "t_s,x_ft,vy_i_mph,average_deceleration_g,pz_lbfs\n0,1,2,0.4,5\n",
             &cells);
    assert_null(cells.units);
    assert_unit_column(&cells, "x", RS_DIM_LENGTH, 1, 0.3048);
    assert_unit_column(&cells, "vy_i", RS_DIM_SPEED, 2, 0.44704);
    assert_unit_column(&cells, "average_deceleration", RS_DIM_ACCELERATION, 3,
                       RS_STANDARD_GRAVITY);
    double scale;
    assert_int_equal(rs_csv_impulse_column(&cells, "pz", &scale), 4);
    rs_csv_free(&cells);
}

/* ---- every CSV rollsim writes ------------------------------------------------------------- */

/* A name that ends in a unit word, as rollsim's CSVs named their columns before. */
static bool names_a_unit(const char *name)
{
    static const char *const words[] = {"_s", "_m", "_ft", "_in", "_mps", "_mph", "_deg",
                                        "_degps", "_radps", "_J", "_ftlb", "_kg", "_lb",
                                        "_Ns", "_lbfs", "_pct", "_g", "]"};
    size_t n = strlen(name);
    for (size_t w = 0; w < sizeof words / sizeof words[0]; w++) {
        size_t m = strlen(words[w]);
        if (n > m && strcmp(name + n - m, words[w]) == 0) return true;
    }
    return false;
}

/* The file written under si and under us: the same names, none naming a unit, a units row
 * under them in each, that of us naming us_unit where si names si_unit (NULL: the same units,
 * a file SI in both). */
static void assert_same_names(const char *si_path, const char *us_path, const char *si_unit,
                              const char *us_unit)
{
    rs_csv_cells si, us;
    read_cells(si_path, &si);
    read_cells(us_path, &us);
    if (!si.units || !us.units) fail_msg("%s: no units row", si.units ? us_path : si_path);
    assert_int_equal(si.widths[0], us.widths[0]);
    assert_int_equal(si.units_width, si.widths[0]);
    bool converted = false;
    for (int c = 0; c < si.widths[0]; c++) {
        const char *name = si.cells[0][c];
        assert_non_null(name);
        assert_string_equal(name, us.cells[0][c]);
        if (names_a_unit(name)) fail_msg("%s: column '%s' names a unit", si_path, name);
        const char *a = rs_csv_unit(&si, c), *b = rs_csv_unit(&us, c);
        if (!si_unit) {
            if ((a == NULL) != (b == NULL) || (a && strcmp(a, b) != 0))
                fail_msg("%s: column '%s': %s under si, %s under us", si_path, name,
                         a ? a : "-", b ? b : "-");
        } else if (a && b && strcmp(a, si_unit) == 0) {
            assert_string_equal(b, us_unit);
            converted = true;
        }
    }
    if (si_unit && !converted) fail_msg("%s: no column in %s", si_path, si_unit);
    rs_csv_free(&si);
    rs_csv_free(&us);
}

static void test_run_and_its_exports_keep_their_names(void **state)
{
    const char *root = *state;
    char si[128], us[128], a[160], b[160];
    join(root, "si", si, sizeof si);
    join(root, "us", us, sizeof us);
    succeeds((const char *const[]){"run", SCENARIO, "--out", si, NULL});
    succeeds((const char *const[]){"run", SCENARIO, "--out", us, "--units", "us", NULL});
    assert_same_names(join(si, "trajectory.csv", a, sizeof a),
                      join(us, "trajectory.csv", b, sizeof b), "m/s", "mph");
    assert_same_names(a, b, "m", "ft");
    assert_same_names(join(si, "impacts.csv", a, sizeof a), join(us, "impacts.csv", b, sizeof b),
                      "N s", "lbf s");
    assert_same_names(a, b, "J", "ft-lb");
    succeeds((const char *const[]){"export", si, "--format", "csv-anim", NULL});
    succeeds((const char *const[]){"export", us, "--format", "csv-anim", "--units", "us", NULL});
    assert_same_names(join(si, "animation.csv", a, sizeof a),
                      join(us, "animation.csv", b, sizeof b), "m", "ft");

    /* analyze --csv and --series, the run against itself. */
    join(root, "series-si.csv", a, sizeof a);
    join(root, "series-us.csv", b, sizeof b);
    char trajectory[160], file[2][160];
    join(si, "trajectory.csv", trajectory, sizeof trajectory);
    const char *units[2] = {"si", "us"}, *series[2] = {a, b};
    for (int u = 0; u < 2; u++) {
        cli_run run = run_cli((const char *const[]){"analyze", trajectory, "--vehicle", VEHICLE,
                                                    "--compare", si, "--csv", "--series",
                                                    series[u], "--units", units[u], NULL});
        if (run.status != 0) fail_msg("analyze: %s", run.err);
        char name[32];
        snprintf(name, sizeof name, "analyze-%s.csv", units[u]);
        join(root, name, file[u], sizeof file[u]);
        write_text(file[u], run.out);
        free_run(&run);
    }
    assert_same_names(file[0], file[1], "kg", "lb");
    assert_same_names(file[0], file[1], "m/s", "mph");
    assert_same_names(a, b, "m/s^2", "ft/s^2");
}

/* sweep, montecarlo and robustness CSVs are SI whatever --units says: the same bytes. */
static void test_batch_csvs_state_their_units_once(void **state)
{
    const char *root = *state;
    char a[160], b[160];
    const char *units[2] = {"si", "us"}, *paths[2] = {a, b};
    join(root, "sweep-si.csv", a, sizeof a);
    join(root, "sweep-us.csv", b, sizeof b);
    for (int u = 0; u < 2; u++)
        succeeds((const char *const[]){"sweep", SCENARIO, "--vary", "launch.speed=30mph,31mph",
                                       "--units", units[u], "--quiet", "--out", paths[u], NULL});
    assert_same_names(a, b, NULL, NULL);
    char *x = read_whole_file(a), *y = read_whole_file(b);
    assert_string_equal(x, y);
    assert_int_equal(strncmp(x, "launch.speed,status,quarter_turns,rest_orientation,"
                                "roll_distance,", 64), 0);
    assert_non_null(strstr(x, "\nmph,,1,,m,m,s,m/s,g,deg/s,1,,,\n"));
    free(x);
    free(y);

    join(root, "mc-si.csv", a, sizeof a);
    join(root, "mc-us.csv", b, sizeof b);
    for (int u = 0; u < 2; u++)
        succeeds((const char *const[]){"montecarlo", SCENARIO, "--samples", "2", "--vary",
                                       "launch.speed=normal(31mph,0.5mph)", "--units", units[u],
                                       "--quiet", "--out", paths[u], NULL});
    assert_same_names(a, b, NULL, NULL);

    char dirs[2][160];
    for (int u = 0; u < 2; u++) {
        char name[32];
        snprintf(name, sizeof name, "robust-%s", units[u]);
        join(root, name, dirs[u], sizeof dirs[u]);
        succeeds((const char *const[]){"run", SCENARIO, "--robustness", "2", "--units", units[u],
                                       "--out", dirs[u], NULL});
    }
    assert_same_names(join(dirs[0], "robustness.csv", a, sizeof a),
                      join(dirs[1], "robustness.csv", b, sizeof b), NULL, NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_units_row_is_told_from_data, make_root, remove_root),
        cmocka_unit_test_setup_teardown(test_unit_in_the_name_still_reads, make_root,
                                        remove_root),
        cmocka_unit_test_setup_teardown(test_run_and_its_exports_keep_their_names, make_root,
                                        remove_root),
        cmocka_unit_test_setup_teardown(test_batch_csvs_state_their_units_once, make_root,
                                        remove_root),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
