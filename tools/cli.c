#include "tools/cli.h"

#include <string.h>

typedef struct subcommand {
    const char *name;
    const char *summary;
    int (*run)(int argc, char **argv, FILE *out, FILE *err);
    void (*help)(FILE *out);
} subcommand;

static const subcommand subcommands[] = {
    {"run", "simulate a rollover from launch to rest (SCENARIO.yaml)", rs_cmd_run, rs_help_run},
    {"sweep", "a grid of runs over any --set paths, in parallel, one CSV row each", rs_cmd_sweep,
     rs_help_sweep},
    {"montecarlo", "runs sampled from distributions of inputs, and the outcomes' statistics",
     rs_cmd_montecarlo, rs_help_montecarlo},
    {"calibrate", "the free parameters that reproduce measured outcomes and impacts",
     rs_cmd_calibrate, rs_help_calibrate},
    {"bench", "full rollovers per second of a scenario on one thread", rs_cmd_bench,
     rs_help_bench},
    {"export", "a run's trajectory as a glTF 2.0 animation (.glb) or an animation CSV",
     rs_cmd_export, rs_help_export},
    {"report", "one self-contained HTML page of a run: outcome, impacts, figures, 3-D view",
     rs_cmd_report, rs_help_report},
    {"plot", "pictures of a run directory, a sweep CSV or a Monte Carlo CSV (PNG, SVG, PDF)",
     rs_cmd_plot, rs_help_plot},
    {"impact", "one vehicle-to-ground impact by the SAE 2008-01-0178 planar model",
     rs_cmd_impact, rs_help_impact},
    {"fit-impact", "find e, mu, phi, r that reproduce a measured impact (or a CSV of them)",
     rs_cmd_fit_impact, rs_help_fit_impact},
    {"analyze", "velocities, forces, energy and impacts (Table 1) of a measured trajectory",
     rs_cmd_analyze, rs_help_analyze},
    {"compare", "two runs, or a run and a measured trajectory: outcomes, impacts, histories",
     rs_cmd_compare, rs_help_compare},
};
enum { SUBCOMMAND_COUNT = sizeof subcommands / sizeof subcommands[0] };

static const subcommand *find_subcommand(const char *name)
{
    for (int i = 0; i < SUBCOMMAND_COUNT; i++)
        if (strcmp(subcommands[i].name, name) == 0) return &subcommands[i];
    return NULL;
}

static void print_usage(FILE *out)
{
    fprintf(out,
            "rollsim %s: a multi-impact vehicle rollover simulator\n\n"
            "usage: rollsim COMMAND [OPTIONS]\n\ncommands:\n",
            ROLLSIM_VERSION);
    for (int i = 0; i < SUBCOMMAND_COUNT; i++)
        fprintf(out, "  %-12s %s\n", subcommands[i].name, subcommands[i].summary);
    fprintf(out, "  %-12s %s\n", "help", "this text, or 'rollsim help COMMAND' for one command");
    fprintf(out,
            "\nEvery dimensional quantity must carry a unit (29.5mph, \"37.6 in\", -62deg/s, 4494lb,\n"
            "225ms); only a zero may stand bare. Output is SI unless --units us.\n");
}

void rs_print_examples(FILE *out, const char *const *lines)
{
    fprintf(out, "\nExamples (from the top of a clone, in order: a later one may read what an "
                 "earlier one wrote):\n");
    for (; *lines; lines++) fprintf(out, "  %s\n", *lines);
}

static int help(int argc, char **argv, FILE *out, FILE *err)
{
    if (argc < 1) {
        print_usage(out);
        return RS_EXIT_OK;
    }
    const subcommand *command = find_subcommand(argv[0]);
    if (!command) {
        fprintf(err, "rollsim help: unknown command '%s'; see 'rollsim help'\n", argv[0]);
        return RS_EXIT_USAGE;
    }
    command->help(out);
    return RS_EXIT_OK;
}

static bool secondary_process;

void rs_cli_set_secondary(void) { secondary_process = true; }

bool rs_cli_primary(void) { return !secondary_process; }

int rs_cli_main(int argc, char **argv, FILE *out, FILE *err)
{
    if (argc < 2) {
        print_usage(err);
        return RS_EXIT_USAGE;
    }
    const char *name = argv[1];
    if (strcmp(name, "--version") == 0 || strcmp(name, "version") == 0) {
        fprintf(out, "rollsim %s\n", ROLLSIM_VERSION);
        return RS_EXIT_OK;
    }
    if (strcmp(name, "help") == 0 || strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0)
        return help(argc - 2, argv + 2, out, err);
    const subcommand *command = find_subcommand(name);
    if (!command) {
        fprintf(err, "rollsim: unknown command '%s'; see 'rollsim help'\n", name);
        return RS_EXIT_USAGE;
    }
    for (int i = 2; i < argc; i++)
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            command->help(out);
            return RS_EXIT_OK;
        }
    return command->run(argc - 2, argv + 2, out, err);
}

int rs_require_options(const rs_option_set *set, const char *const *names, FILE *err)
{
    for (const char *const *name = names; *name; name++)
        if (!rs_option_is_set(set, *name)) {
            fprintf(err, "rollsim %s: --%s is required; see 'rollsim help %s'\n", set->command,
                    *name, set->command);
            return -1;
        }
    return 0;
}

int rs_read_impact_body(const rs_option_set *set, rs_impact_body *body, FILE *err)
{
    bool weight = rs_option_is_set(set, "weight"), mass = rs_option_is_set(set, "mass");
    if (weight == mass) {
        fprintf(err, "rollsim %s: give exactly one of --weight and --mass\n", set->command);
        return -1;
    }
    if (rs_require_options(set, (const char *const[]){"k", NULL}, err) != 0) return -1;
    body->mass = weight ? rs_option(set, "weight")->value / RS_STANDARD_GRAVITY
                        : rs_option(set, "mass")->value;
    body->roll_gyration = rs_option(set, "k")->value;
    return 0;
}

int rs_read_velocity_before(const rs_option_set *set, rs_roll_plane_velocity *v, FILE *err)
{
    if (rs_require_options(set, (const char *const[]){"vy", "vz", "omega", NULL}, err) != 0)
        return -1;
    v->ground = rs_option(set, "vy")->value;
    v->vertical = rs_option(set, "vz")->value;
    v->roll_rate = rs_option(set, "omega")->value;
    return 0;
}

int rs_read_unit_system(const rs_option_set *set, rs_unit_system *units, FILE *err)
{
    *units = RS_UNITS_SI;
    if (!rs_option_is_set(set, "units")) return 0;
    char message[160];
    if (rs_parse_unit_system(rs_option(set, "units")->text, units, message, sizeof message) != 0) {
        fprintf(err, "rollsim %s: --units: %s\n", set->command, message);
        return -1;
    }
    return 0;
}
