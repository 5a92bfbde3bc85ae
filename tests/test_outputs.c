/* Outputs that are whole or absent, and batches that keep their work (issue 11): the atomic
 * file helper, a run directory holding one run's files and refusing a second writer, standard
 * output checked at exit, and sweeps and Monte Carlo interrupted by a signal keeping their
 * finished rows and resuming to the bytes of an uninterrupted batch. */
#include "tests/test_helpers.h"
#include "tests/read_file.h"
#include "tests/cli_run.h"
#include "tests/batch_child.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "tools/atomic_file.h"
#include "tools/run_dir.h"

/* After the rollsim headers, as the system headers define macros with common names. */
#include <sys/wait.h>

#define SCENARIO ROLLSIM_CONFIGS "/scenarios/j2114-ford-suv.yaml"

/* Fontconfig (under PLplot's cairo, for run --plot) keeps its caches to the end of the process;
 * not a leak of rollsim's (as in tests/test_plot.c). Read by LeakSanitizer in the sanitizer build. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void)
{
    return "leak:libfontconfig.so\n";
}

/* ---- a scratch directory, removed with everything in it ---------------------------------- */

static int make_scratch(void **state)
{
    char *path = malloc(64);
    if (!path) return -1;
    snprintf(path, 64, "/tmp/rollsim-outputs-XXXXXX");
    if (!mkdtemp(path)) {
        free(path);
        return -1;
    }
    *state = path;
    return 0;
}

/* path and, when it is a directory, everything in it. */
static int remove_tree(const char *path)
{
    struct stat st;
    if (lstat(path, &st) != 0) return -1;
    if (S_ISDIR(st.st_mode)) {
        DIR *dir = opendir(path);
        if (!dir) return -1;
        for (struct dirent *e; (e = readdir(dir));) {
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
            char child[512];
            snprintf(child, sizeof child, "%s/%s", path, e->d_name);
            remove_tree(child);
        }
        closedir(dir);
    }
    return remove(path);
}

static int remove_scratch(void **state)
{
    char *path = *state;
    int status = remove_tree(path);
    free(path);
    return status;
}

static void join(char *out, size_t size, const char *dir, const char *name)
{
    snprintf(out, size, "%s/%s", dir, name);
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

static bool exists(const char *path)
{
    return access(path, F_OK) == 0;
}

/* The names in dir, sorted and joined by spaces (dot files included, . and .. not). */
static void list_directory(const char *dir, char *out, size_t size)
{
    struct dirent **entries;
    int n = scandir(dir, &entries, NULL, alphasort);
    assert_true(n >= 0);
    out[0] = '\0';
    for (int i = 0; i < n; i++) {
        const char *name = entries[i]->d_name;
        if (strcmp(name, ".") != 0 && strcmp(name, "..") != 0) {
            size_t used = strlen(out);
            snprintf(out + used, size - used, "%s%s", used ? " " : "", name);
        }
        free(entries[i]);
    }
    free(entries);
}

/* ---- the atomic file helper -------------------------------------------------------------- */

static void test_abandoned_file_leaves_the_old_one(void **state)
{
    const char *dir = *state;
    char path[128], listing[512], err[256];
    join(path, sizeof path, dir, "summary.json");
    write_text(path, "old\n");
    rs_atomic_file file;
    assert_int_equal(rs_atomic_open(&file, path, err, sizeof err), 0);
    fprintf(file.stream, "new, half written");
    rs_atomic_abandon(&file);
    char *text = read_whole_file(path);
    assert_string_equal(text, "old\n");
    free(text);
    list_directory(dir, listing, sizeof listing);
    assert_string_equal(listing, "summary.json");   /* no temporary file left behind */
}

static void test_committed_file_replaces_the_old_one(void **state)
{
    const char *dir = *state;
    char path[128], listing[512], err[256];
    join(path, sizeof path, dir, "summary.json");
    write_text(path, "old\n");
    rs_atomic_file file;
    assert_int_equal(rs_atomic_open(&file, path, err, sizeof err), 0);
    fprintf(file.stream, "new\n");
    /* Until the commit, readers see the old file whole. */
    char *before = read_whole_file(path);
    assert_string_equal(before, "old\n");
    free(before);
    assert_int_equal(rs_atomic_commit(&file, err, sizeof err), 0);
    char *text = read_whole_file(path);
    assert_string_equal(text, "new\n");
    free(text);
    list_directory(dir, listing, sizeof listing);
    assert_string_equal(listing, "summary.json");
}

static void test_failed_write_names_the_file_and_the_os_error(void **state)
{
    (void)state;
    char err[256];
    rs_atomic_file file;
    assert_int_equal(rs_atomic_open(&file, "/dev/full", err, sizeof err), 0);
    fprintf(file.stream, "rows\n");
    assert_int_equal(rs_atomic_commit(&file, err, sizeof err), -1);
    assert_contains(err, "/dev/full");
    assert_contains(err, "No space left on device");
    struct stat st;   /* a device is written in place, never replaced by a file */
    assert_int_equal(stat("/dev/full", &st), 0);
    assert_true(S_ISCHR(st.st_mode));
    assert_int_equal(rs_atomic_open(&file, "/no/such/dir/out.csv", err, sizeof err), -1);
    assert_contains(err, "/no/such/dir/out.csv");
    assert_contains(err, "No such file or directory");
}

/* ---- a run directory ---------------------------------------------------------------------- */

static void run_into(const char *dir, bool plot)
{
    cli_run run = run_cli((const char *const[]){"run", SCENARIO, "--out", dir,
                                                plot ? "--plot" : NULL, NULL});
    if (run.status != RS_EXIT_OK) fail_msg("exit status %d, stderr: %s", run.status, run.err);
    free_run(&run);
}

static void test_second_run_leaves_only_its_files(void **state)
{
    const char *scratch = *state;
    char dir[128], user_file[160], listing[1024];
    join(dir, sizeof dir, scratch, "run");
    run_into(dir, true);
    list_directory(dir, listing, sizeof listing);
    assert_contains(listing, "filmstrip.png");
    join(user_file, sizeof user_file, dir, "notes.txt");
    write_text(user_file, "the user's own\n");

    run_into(dir, false);
    list_directory(dir, listing, sizeof listing);
    assert_string_equal(listing, ".rollsim-manifest .rollsim.lock impacts.csv notes.txt "
                                 "summary.json trajectory.csv");
    char *notes = read_whole_file(user_file);
    assert_string_equal(notes, "the user's own\n");
    free(notes);
}

static void test_second_writer_is_refused(void **state)
{
    const char *scratch = *state;
    char dir[128], lock[192], summary[192];
    join(dir, sizeof dir, scratch, "run");
    assert_int_equal(mkdir(dir, 0777), 0);
    join(lock, sizeof lock, dir, RS_RUN_DIR_LOCK);
    int fd = open(lock, O_RDWR | O_CREAT, 0666);
    assert_true(fd >= 0);
    assert_int_equal(flock(fd, LOCK_EX | LOCK_NB), 0);   /* another writer, as far as run knows */

    cli_run run = run_cli((const char *const[]){"run", SCENARIO, "--out", dir, NULL});
    assert_int_not_equal(run.status, RS_EXIT_OK);
    assert_contains(run.err, "another rollsim is writing this directory");
    assert_contains(run.err, dir);
    join(summary, sizeof summary, dir, "summary.json");
    assert_false(exists(summary));
    free_run(&run);

    close(fd);   /* the other writer is done: now it runs */
    run_into(dir, false);
    assert_true(exists(summary));
}

/* ---- standard output ------------------------------------------------------------------------ */

static void test_lost_standard_output_is_a_failure(void **state)
{
    const char *scratch = *state;
    char err_path[128], command[1024];
    join(err_path, sizeof err_path, scratch, "stderr.txt");
    static const char *const commands[] = {
        "run " SCENARIO,
        "run " SCENARIO " --json",
        "sweep " SCENARIO " --vary launch.speed=30mph:31mph:2 --quiet",
        "montecarlo " SCENARIO " --samples 3 --vary 'launch.speed=normal(31mph,0.5mph)' --quiet",
        "impact --weight 4494lb --k 2.12ft --vy 29.5mph --vz -3.4mph --omega -62deg/s "
        "--phi 100.18deg --r 37.596in --e 0.48 --mu -0.421 --dt 0.225s",
        "fit-impact --csv " ROLLSIM_TEST_DATA "/impacts-2008-01-0178.csv",
        "help",
        "help sweep",
        "--version",
    };
    for (size_t i = 0; i < sizeof commands / sizeof *commands; i++) {
        snprintf(command, sizeof command, "'%s' %s > /dev/full 2> '%s'", ROLLSIM_BINARY,
                 commands[i], err_path);
        int status = system(command);
        assert_true(WIFEXITED(status));
        if (WEXITSTATUS(status) == 0) fail_msg("'rollsim %s > /dev/full' exited 0", commands[i]);
        char *err = read_whole_file(err_path);
        assert_contains(err, "standard output");
        assert_contains(err, "No space left on device");
        free(err);
        /* The same command to a file succeeds: the failure was the output's. */
        snprintf(command, sizeof command, "'%s' %s > /dev/null 2>&1", ROLLSIM_BINARY, commands[i]);
        assert_int_equal(system(command), 0);
    }
}

/* ---- interrupted batches -------------------------------------------------------------------- */

/* Starts "rollsim args..." as a child, waits until `partial` holds the header (names and units) and a row, sends
 * `signal_number`, and returns the child's exit status. */
static int interrupt_batch(const char *const *args, const char *partial, int signal_number,
                           const char *log)
{
    char *argv[CLI_RUN_MAX_ARGS];
    int argc = 0;
    argv[argc++] = (char *)ROLLSIM_BINARY;
    for (const char *const *a = args; *a; a++) argv[argc++] = (char *)*a;
    argv[argc] = NULL;
    pid_t child = fork();
    assert_true(child >= 0);
    if (child == 0) {
        int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0666);
        dup2(fd, 1);
        dup2(fd, 2);
        execv(ROLLSIM_BINARY, argv);
        _exit(127);
    }
    wait_for_a_row(child, partial);
    int status;
    assert_int_equal(kill(child, signal_number), 0);
    assert_int_equal(waitpid(child, &status, 0), child);
    assert_true(WIFEXITED(status));
    return WEXITSTATUS(status);
}

static void assert_same_bytes(const char *path, const char *reference)
{
    size_t size, reference_size;
    unsigned char *bytes = read_file(path, &size), *expected = read_file(reference, &reference_size);
    assert_int_equal(size, reference_size);
    assert_memory_equal(bytes, expected, size);
    free(bytes);
    free(expected);
}

/* A batch (args with the output path as "OUT" and room for two more) interrupted by a signal,
 * then resumed: the finished rows kept, the exit status 128 + the signal, and the resumed file
 * the bytes of an uninterrupted batch's. */
static void check_interrupted_batch(const char *scratch, const char **args, long rows,
                                    int signal_number)
{
    char out[128], partial[160], reference[128], log[128];
    join(out, sizeof out, scratch, "batch.csv");
    join(partial, sizeof partial, scratch, "batch.csv.partial");
    join(reference, sizeof reference, scratch, "reference.csv");
    join(log, sizeof log, scratch, "log.txt");
    int out_at = 0;
    while (strcmp(args[out_at], "OUT") != 0) out_at++;

    args[out_at] = out;
    int status = interrupt_batch(args, partial, signal_number, log);
    char *said = read_whole_file(log);
    if (status != 128 + signal_number) fail_msg("exit status %d: %s", status, said);
    assert_contains(said, "interrupted");
    assert_contains(said, partial);
    free(said);
    assert_false(exists(out));   /* whole or absent */
    long kept = count_lines(partial) - 2;   /* the names and the units */
    assert_true(kept >= 1);
    assert_true(kept < rows);

    /* Resumed, on another number of threads. */
    const char *resume[CLI_RUN_MAX_ARGS];
    int n = 0;
    for (const char **a = args; *a; a++) resume[n++] = strcmp(*a, "1") == 0 ? "2" : *a;
    resume[n++] = "--resume";
    resume[n] = NULL;
    cli_run resumed = run_cli(resume);
    if (resumed.status != RS_EXIT_OK) fail_msg("--resume: %d: %s", resumed.status, resumed.err);
    assert_contains(resumed.err, "resuming");
    free_run(&resumed);
    assert_false(exists(partial));
    assert_int_equal(count_lines(out), rows + 2);

    args[out_at] = reference;
    cli_run uninterrupted = run_cli(args);
    assert_int_equal(uninterrupted.status, RS_EXIT_OK);
    free_run(&uninterrupted);
    assert_same_bytes(out, reference);
}

enum { SWEEP_ROWS = 1200, SAMPLES = 1200 };

static void test_interrupted_sweep_keeps_its_rows_and_resumes(void **state)
{
    const char *args[] = {"sweep", SCENARIO, "--vary", "launch.speed=28mph:34mph:40", "--vary",
                          "vehicle.contact.roof.friction=0.1:0.3:30", "--threads", "1",
                          "--quiet", "--out", "OUT", NULL};
    check_interrupted_batch(*state, args, SWEEP_ROWS, SIGINT);
}

static void test_interrupted_montecarlo_keeps_its_rows_and_resumes(void **state)
{
    const char *args[] = {"montecarlo", SCENARIO, "--samples", "1200", "--seed", "7", "--vary",
                          "launch.speed=normal(31mph,0.5mph)", "--vary",
                          "vehicle.contact.roof.friction=uniform(0.12,0.25)", "--threads", "1",
                          "--quiet", "--out", "OUT", NULL};
    check_interrupted_batch(*state, args, SAMPLES, SIGTERM);
}

static void test_resume_of_another_batch_is_refused(void **state)
{
    const char *scratch = *state;
    char out[128], partial[160];
    join(out, sizeof out, scratch, "batch.csv");
    join(partial, sizeof partial, scratch, "batch.csv.partial");
    cli_run first = run_cli((const char *const[]){"montecarlo", SCENARIO, "--samples", "4",
        "--seed", "1", "--vary", "launch.speed=normal(31mph,0.5mph)", "--quiet", "--out", out,
        NULL});
    assert_int_equal(first.status, RS_EXIT_OK);
    free_run(&first);
    /* A partial file of seed 1's first rows, resumed as seed 2: its rows are not seed 2's. */
    char *rows = read_whole_file(out);
    char *third_line = strchr(strchr(strchr(rows, '\n') + 1, '\n') + 1, '\n') + 1;
    *third_line = '\0';
    write_text(partial, rows);
    free(rows);
    cli_run other = run_cli((const char *const[]){"montecarlo", SCENARIO, "--samples", "4",
        "--seed", "2", "--vary", "launch.speed=normal(31mph,0.5mph)", "--quiet", "--out", out,
        "--resume", NULL});
    assert_int_not_equal(other.status, RS_EXIT_OK);
    assert_contains(other.err, "batch.csv.partial: line 3 is not row 0 of this montecarlo");
    free_run(&other);
    assert_int_equal(count_lines(partial), 3);   /* left as it was */
}

static void test_montecarlo_out_that_cannot_be_written_is_named(void **state)
{
    (void)state;
    cli_run full = run_cli((const char *const[]){"montecarlo", SCENARIO, "--samples", "3",
        "--vary", "launch.speed=normal(31mph,0.5mph)", "--quiet", "--out", "/dev/full", NULL});
    assert_int_not_equal(full.status, RS_EXIT_OK);
    assert_contains(full.err, "/dev/full");
    assert_contains(full.err, "No space left on device");
    free_run(&full);
    cli_run proc = run_cli((const char *const[]){"montecarlo", SCENARIO, "--samples", "3",
        "--vary", "launch.speed=normal(31mph,0.5mph)", "--quiet", "--out", "/proc/version", NULL});
    assert_int_not_equal(proc.status, RS_EXIT_OK);
    assert_contains(proc.err, "/proc/version: cannot write");
    assert_contains(proc.err, strerror(ENOENT));
    free_run(&proc);
}

#define WITH_SCRATCH(test) cmocka_unit_test_setup_teardown(test, make_scratch, remove_scratch)

int main(void)
{
    const struct CMUnitTest tests[] = {
        WITH_SCRATCH(test_abandoned_file_leaves_the_old_one),
        WITH_SCRATCH(test_committed_file_replaces_the_old_one),
        cmocka_unit_test(test_failed_write_names_the_file_and_the_os_error),
        WITH_SCRATCH(test_second_run_leaves_only_its_files),
        WITH_SCRATCH(test_second_writer_is_refused),
        WITH_SCRATCH(test_lost_standard_output_is_a_failure),
        WITH_SCRATCH(test_interrupted_sweep_keeps_its_rows_and_resumes),
        WITH_SCRATCH(test_interrupted_montecarlo_keeps_its_rows_and_resumes),
        WITH_SCRATCH(test_resume_of_another_batch_is_refused),
        cmocka_unit_test(test_montecarlo_out_that_cannot_be_written_is_named),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
