#include "tools/batch_output.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tools/run_output.h"

rs_csv_heading rs_batch_input_heading(const char *key, const char *unit)
{
    return (rs_csv_heading){key, unit[0] ? unit : "1"};
}

void rs_write_batch_header(FILE *out, const rs_csv_heading *inputs, int input_count)
{
    /* SI, whatever --units says: rs_write_outcome_row's values. */
    static const rs_csv_heading outcomes[] = {
        {"status", ""},          {"quarter_turns", "1"},         {"rest_orientation", ""},
        {"roll_distance", "m"},  {"travel_distance", "m"},       {"duration", "s"},
        {"trip_speed", "m/s"},   {"average_deceleration", "g"},  {"peak_roll_rate", "deg/s"},
        {"impact_count", "1"},   {"end", ""},                    {"state_hash", ""},
        {"error", ""}};
    const rs_csv_heading *lists[] = {inputs, outcomes};
    const int counts[] = {input_count, sizeof outcomes / sizeof outcomes[0]};
    rs_csv_write_heading_lists(out, lists, counts, 2);
}

/* A field CSV-safe: quoted, with quotes doubled. */
static void write_quoted(FILE *out, const char *text)
{
    fputc('"', out);
    for (const char *p = text; *p; p++) {
        if (*p == '"') fputc('"', out);
        fputc(*p == '\n' ? ' ' : *p, out);
    }
    fputc('"', out);
}

void rs_write_outcome_row(FILE *out, const rs_batch_result *r)
{
    if (!r->ok) {
        fprintf(out, ",failed,,,,,,,,,,,,");
        write_quoted(out, r->error);
        return;
    }
    const rs_outcome *o = &r->outcome;
    const double g = RS_STANDARD_GRAVITY;
    char hash[17];
    rs_format_state_hash(o->state_hash, hash);
    fprintf(out, ",ok,%d,%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.3f,%d,%s,%s,", o->quarter_turns,
            rs_rest_orientation_name(o->rest_orientation), o->roll_distance, o->travel_distance,
            o->duration, o->trip_speed, o->average_deceleration / g,
            o->peak_roll_rate * 180.0 / M_PI, r->impact_count, rs_run_end_name(o->end), hash);
}

/* The next comma-separated field of *text, unquoted, into out; *text moves past its comma. */
static void next_field(const char **text, char *out, size_t size)
{
    const char *p = *text;
    size_t n = 0;
    if (*p == '"') {
        for (p++; *p && !(*p == '"' && p[1] != '"'); p++) {
            if (*p == '"') p++;   /* a doubled quote */
            if (n + 1 < size) out[n++] = *p;
        }
        if (*p == '"') p++;
    } else {
        for (; *p && *p != ','; p++)
            if (n + 1 < size) out[n++] = *p;
    }
    out[n] = '\0';
    *text = *p == ',' ? p + 1 : p;
}

static int name_index(const char *name, const char *(*name_of)(int), int count)
{
    for (int i = 0; i < count; i++)
        if (strcmp(name, name_of(i)) == 0) return i;
    return -1;
}

static const char *rest_name(int i) { return rs_rest_orientation_name((rs_rest_orientation)i); }
static const char *end_name(int i) { return rs_run_end_name((rs_run_end)i); }

int rs_read_outcome_row(const char *text, rs_batch_result *r)
{
    enum { FIELDS = 14 };
    char field[FIELDS][RS_BATCH_ERROR_MAX];
    memset(r, 0, sizeof *r);
    if (*text++ != ',') return -1;
    for (int i = 0; i < FIELDS; i++) next_field(&text, field[i], sizeof field[i]);
    if (*text != '\0') return -1;
    if (strcmp(field[0], "failed") == 0) {
        snprintf(r->error, sizeof r->error, "%s", field[13]);
        return 0;
    }
    if (strcmp(field[0], "ok") != 0) return -1;
    rs_outcome *o = &r->outcome;
    const double g = RS_STANDARD_GRAVITY;
    int rest = name_index(field[2], rest_name, RS_REST_NONE + 1);
    int end = name_index(field[10], end_name, RS_END_MAX_IMPACTS + 1);
    if (rest < 0 || end < 0) return -1;
    r->ok = true;
    o->quarter_turns = atoi(field[1]);
    o->rest_orientation = (rs_rest_orientation)rest;
    o->roll_distance = strtod(field[3], NULL);
    o->travel_distance = strtod(field[4], NULL);
    o->duration = strtod(field[5], NULL);
    o->trip_speed = strtod(field[6], NULL);
    o->average_deceleration = strtod(field[7], NULL) * g;
    o->peak_roll_rate = strtod(field[8], NULL) * M_PI / 180.0;
    r->impact_count = atoi(field[9]);
    o->end = (rs_run_end)end;
    o->state_hash = strtoull(field[11], NULL, 16);
    return 0;
}
