/* Every example runs: the `build/rollsim ...` lines of README.md's code blocks and the
 * `  rollsim ...` lines under the "Examples" heading of every `rollsim help COMMAND`, each run
 * with the built binary in a temporary directory where configs/ and tests/ are the source
 * tree's, and each must exit 0. README's examples run in one directory in order (a later one
 * reads what an earlier one wrote, as a reader following it would); each command's help
 * examples in a directory of their own. Lines that need chromium are skipped, with the reason
 * printed, when it is not installed; nothing else is skipped. */
#define _XOPEN_SOURCE 700   /* nftw, mkdtemp, symlink */

#include "tests/test_helpers.h"
#include "tests/cli_run.h"
#include "tests/read_file.h"

#include <ftw.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define SOURCE_DIR ROLLSIM_CONFIGS "/.."
#define CHROMIUM "/usr/bin/chromium"

enum { MAX_EXAMPLES = 128, EXAMPLE_MAX = 1024 };

typedef struct example_list {
    char line[MAX_EXAMPLES][EXAMPLE_MAX];   /* the arguments after "rollsim" */
    int count;
} example_list;

/* ---- reading the examples ------------------------------------------------------------------ */

/* Cuts a trailing "# comment" that is outside quotes. */
static void cut_comment(char *text)
{
    bool quoted = false;
    for (char *p = text; *p; p++) {
        if (*p == '"') quoted = !quoted;
        if (!quoted && *p == '#' && (p == text || p[-1] == ' ')) {
            *p = '\0';
            break;
        }
    }
    size_t n = strlen(text);
    while (n > 0 && (text[n - 1] == ' ' || text[n - 1] == '\t')) text[--n] = '\0';
}

static void add_example(example_list *list, const char *arguments)
{
    size_t length = strlen(arguments);
    assert_true(list->count < MAX_EXAMPLES && length < EXAMPLE_MAX);
    memcpy(list->line[list->count++], arguments, length + 1);
}

/* The logical lines of text (a trailing backslash joins the next), one at a time: *cursor
 * moves on; NULL at the end. */
static const char *next_logical_line(const char **cursor, char *out, size_t size)
{
    if (!**cursor) return NULL;
    size_t used = 0;
    out[0] = '\0';
    for (;;) {
        const char *end = strchr(*cursor, '\n');
        size_t length = end ? (size_t)(end - *cursor) : strlen(*cursor);
        bool continued = length > 0 && (*cursor)[length - 1] == '\\';
        size_t take = continued ? length - 1 : length;
        if (used + take + 1 < size) {
            memcpy(out + used, *cursor, take);
            used += take;
            out[used] = '\0';
        }
        *cursor = end ? end + 1 : *cursor + length;
        if (!continued || !end) return out;
        /* the continuation's indentation becomes one space */
        while (**cursor == ' ') (*cursor)++;
        if (used + 2 < size && (used == 0 || out[used - 1] != ' ')) {
            out[used++] = ' ';
            out[used] = '\0';
        }
    }
}

/* README.md: in ``` blocks, every "build/rollsim ..." (also after "&&"). */
static void readme_examples(example_list *list, int *not_rollsim)
{
    size_t size;
    char *text = (char *)read_file(SOURCE_DIR "/README.md", &size);
    assert_non_null(text);
    const char *cursor = text;
    char line[EXAMPLE_MAX * 2];
    bool in_block = false;
    while (next_logical_line(&cursor, line, sizeof line)) {
        if (strncmp(line, "```", 3) == 0) {
            in_block = !in_block;
            continue;
        }
        if (!in_block) continue;
        cut_comment(line);
        bool found = false;
        for (char *segment = line; segment;) {
            char *and = strstr(segment, " && ");
            if (and) *and = '\0';
            while (*segment == ' ') segment++;
            if (strncmp(segment, "build/rollsim ", 14) == 0) {
                add_example(list, segment + 14);
                found = true;
            }
            segment = and ? and + 4 : NULL;
        }
        if (!found && strstr(line, "build/rollsim")) {
            printf("  README, not run (not a rollsim command line): %s\n", line);
            ++*not_rollsim;
        }
    }
    free(text);
}

/* The commands `rollsim help` lists, "help" aside. */
static int help_commands(char names[][32], int max)
{
    cli_run run = run_cli((const char *const[]){"help", NULL});
    assert_int_equal(run.status, RS_EXIT_OK);
    const char *section = strstr(run.out, "commands:\n");
    assert_non_null(section);
    int count = 0;
    for (const char *p = strchr(section, '\n') + 1; strncmp(p, "  ", 2) == 0;
         p = strchr(p, '\n') + 1) {
        char name[32];
        if (sscanf(p, " %31s", name) == 1 && strcmp(name, "help") != 0 && count < max)
            snprintf(names[count++], sizeof names[0], "%s", name);
    }
    free_run(&run);
    return count;
}

/* The "  rollsim ..." lines under the "Examples" heading of `rollsim help COMMAND`; a "  # ..."
 * line between them says what the next one shows and is passed over. */
static void help_examples(const char *command, example_list *list)
{
    cli_run run = run_cli((const char *const[]){"help", command, NULL});
    assert_int_equal(run.status, RS_EXIT_OK);
    const char *heading = strstr(run.out, "\nExamples");
    if (!heading) fail_msg("'rollsim help %s' has no Examples section", command);
    const char *cursor = strchr(heading + 1, '\n') + 1;
    char line[EXAMPLE_MAX * 2];
    while (next_logical_line(&cursor, line, sizeof line)) {
        if (strncmp(line, "  # ", 4) == 0) continue;
        if (strncmp(line, "  rollsim ", 10) != 0) break;
        cut_comment(line);
        add_example(list, line + 10);
    }
    if (list->count == 0) fail_msg("'rollsim help %s': no example under its heading", command);
    free_run(&run);
}

/* ---- running them -------------------------------------------------------------------------- */

static int remove_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st;
    (void)flag;
    (void)ftw;
    return remove(path);
}

/* A directory with configs/ and tests/ of the source tree in it. */
static void make_work_dir(char *dir, size_t size)
{
    snprintf(dir, size, "/tmp/rollsim-examples-XXXXXX");
    assert_non_null(mkdtemp(dir));
    char link[256];
    snprintf(link, sizeof link, "%s/configs", dir);
    assert_int_equal(symlink(ROLLSIM_CONFIGS, link), 0);
    snprintf(link, sizeof link, "%s/tests", dir);
    assert_int_equal(symlink(ROLLSIM_TEST_DATA "/..", link), 0);
}

static double seconds_since(const struct timespec *start)
{
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    return (double)(now.tv_sec - start->tv_sec) + 1e-9 * (double)(now.tv_nsec - start->tv_nsec);
}

/* Runs each example in dir with the shell, as a reader would type it. Returns the failures. */
static int run_examples(const char *where, const char *dir, const example_list *list)
{
    int failures = 0;
    bool have_chromium = access(CHROMIUM, X_OK) == 0;
    for (int i = 0; i < list->count; i++) {
        const char *arguments = list->line[i];
        if (!have_chromium && strstr(arguments, "--pdf")) {
            printf("  %s: skipped, %s is not installed: rollsim %s\n", where, CHROMIUM,
                   arguments);
            continue;
        }
        char command[EXAMPLE_MAX + 512];
        snprintf(command, sizeof command, "cd '%s' && '%s' %s > .example.log 2>&1", dir,
                 ROLLSIM_BINARY, arguments);
        struct timespec start;
        clock_gettime(CLOCK_MONOTONIC, &start);
        int status = system(command);
        double elapsed = seconds_since(&start);
        bool ok = status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
        printf("  %s: %s in %.2f s: rollsim %s\n", where, ok ? "ok" : "FAILED", elapsed,
               arguments);
        if (ok) continue;
        failures++;
        char log[320];
        snprintf(log, sizeof log, "%s/.example.log", dir);
        size_t size;
        char *output = (char *)read_file(log, &size);
        printf("    exit status %d; it printed:\n%s\n", WIFEXITED(status) ? WEXITSTATUS(status) : -1,
               output ? output : "(nothing)");
        free(output);
    }
    return failures;
}

static void test_readme_examples_run(void **state)
{
    (void)state;
    static example_list list;
    int not_rollsim = 0;
    readme_examples(&list, &not_rollsim);
    assert_true(list.count >= 10);
    char dir[64];
    make_work_dir(dir, sizeof dir);
    int failures = run_examples("README.md", dir, &list);
    nftw(dir, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
    if (failures > 0) fail_msg("%d of README.md's %d examples failed", failures, list.count);
}

static void test_help_examples_run(void **state)
{
    (void)state;
    char names[32][32];
    int commands = help_commands(names, 32);
    assert_true(commands >= 12);
    int failures = 0;
    for (int c = 0; c < commands; c++) {
        static example_list list;
        list.count = 0;
        help_examples(names[c], &list);
        char dir[64], where[80];
        make_work_dir(dir, sizeof dir);
        snprintf(where, sizeof where, "help %.31s", names[c]);
        failures += run_examples(where, dir, &list);
        nftw(dir, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
    }
    if (failures > 0) fail_msg("%d help examples failed", failures);
}

/* The reader of the examples: continuation lines joined, comments cut, quotes kept. */
static void test_examples_are_read_as_typed(void **state)
{
    (void)state;
    char line[256];
    const char *cursor = "rollsim a \\\n    --b \"x # y\"   # a comment\nnext\n";
    assert_non_null(next_logical_line(&cursor, line, sizeof line));
    cut_comment(line);
    assert_string_equal(line, "rollsim a --b \"x # y\"");
    assert_non_null(next_logical_line(&cursor, line, sizeof line));
    assert_string_equal(line, "next");
    assert_null(next_logical_line(&cursor, line, sizeof line));
}

int main(void)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_examples_are_read_as_typed),
        cmocka_unit_test(test_readme_examples_run),
        cmocka_unit_test(test_help_examples_run),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
