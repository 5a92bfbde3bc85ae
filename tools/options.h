/* Command-line options of the rollsim subcommands: a table of specs per subcommand, parsed into
 * SI values with their units. Errors name the subcommand and the option. */
#ifndef ROLLSIM_TOOLS_OPTIONS_H
#define ROLLSIM_TOOLS_OPTIONS_H

#include <stdbool.h>
#include <stdio.h>

#include "sim/base/units.h"

typedef enum rs_option_kind {
    RS_OPTION_QUANTITY,     /* a number with an optional unit of `dimension` */
    RS_OPTION_RANGE,        /* LO:HI with units */
    RS_OPTION_INTEGER,      /* a whole number */
    RS_OPTION_TEXT,         /* a file name, a list, a word */
    RS_OPTION_FLAG,         /* takes no value */
    RS_OPTION_LIST          /* text, may be given many times (--set K=V --set K=V) */
} rs_option_kind;

typedef struct rs_option_spec {
    const char *name;        /* without the leading "--" */
    rs_option_kind kind;
    rs_dimension dimension;
    const char *help;
} rs_option_spec;

#define RS_OPTION_LIST_MAX 64

typedef struct rs_option_value {
    bool set;
    double value;            /* QUANTITY (SI), INTEGER */
    double lo, hi;           /* RANGE (SI) */
    const char *text;        /* the text as given (NULL for a FLAG); a LIST's last */
    const char *items[RS_OPTION_LIST_MAX];   /* a LIST's texts, in order */
    int item_count;
} rs_option_value;

typedef struct rs_option_set {
    const char *command;             /* "impact": for messages */
    const rs_option_spec *specs;
    int count;
    rs_option_value *values;         /* count of them, filled by rs_parse_options */
    const char *positional[8];       /* arguments that are not options */
    int positional_count;
} rs_option_set;

/* Parses argv[0..argc) ("--vy 29.5mph", "--vy=29.5mph", a value may start with '-').
 * Returns 0, or -1 after printing one line to err that names the option and what it expected. */
int rs_parse_options(rs_option_set *set, int argc, char **argv, FILE *err);

/* The value of option `name`; NULL if the spec table has no such option (a programming error). */
const rs_option_value *rs_option(const rs_option_set *set, const char *name);
bool rs_option_is_set(const rs_option_set *set, const char *name);

/* A whole-number option checked against [lo, hi] before it is cast (1e11 threads is an error,
 * not an overflow): *out is it, or fallback when it is absent. Returns 0, or -1 after printing
 * "COMMAND: --name N: expected a whole number from LO to HI" to err. */
int rs_option_whole(const rs_option_set *set, const char *name, long fallback, long lo, long hi,
                    long *out, FILE *err);

/* The most threads a batch takes (--threads): far above any machine's cores, and an int. */
#define RS_MAX_THREADS 4096

/* Prints "  --name VALUE   help" for every option. */
void rs_print_option_help(const rs_option_set *set, FILE *out);

#endif
