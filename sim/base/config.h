/* Configuration documents: YAML files (libyaml) read into a tree that remembers where every
 * value came from, overridden by --set KEY=VALUE paths, and read by typed getters that convert
 * units and check ranges. Every key a getter asks for (present or not) becomes a valid path; after
 * a model is built, rs_config_check_unused() rejects any key in the file, or any --set path, that
 * nothing asked for, naming the nearest valid paths.
 *
 * Errors name the file, the line and the key path ("configs/x.yaml:12: vehicle.mass: '-5 kg' must
 * be > 0"). The reader keeps the first error; later getters return their fallback, so a loader
 * can read a whole section and check once. */
#ifndef ROLLSIM_SIM_BASE_CONFIG_H
#define ROLLSIM_SIM_BASE_CONFIG_H

#include <stdbool.h>
#include <stddef.h>

#include "sim/base/units.h"

typedef struct rs_config rs_config;
typedef struct rs_config_node rs_config_node;

typedef enum rs_config_node_type {
    RS_CONFIG_SCALAR,
    RS_CONFIG_MAP,
    RS_CONFIG_SEQUENCE
} rs_config_node_type;

/* Parses a YAML file (one document; anchors and aliases are refused). 0, or -1 with err. */
int rs_config_load(const char *path, rs_config **config, char *err, size_t errlen);
/* The same from text; `name` stands for the file in messages. */
int rs_config_parse(const char *name, const char *text, rs_config **config, char *err,
                    size_t errlen);
void rs_config_free(rs_config *config);

/* A deep copy: every node with its file, line, path and scalar, the keys' used flags, the file
 * names and the set of asked-for paths. The copy owns all of it: freeing or changing one leaves
 * the other as it was. Only reads `config`, so one config may be cloned by many threads at once
 * (as long as none of them writes it). NULL if out of memory (or config NULL). */
rs_config *rs_config_clone(const rs_config *config);

/* Applies "a.b.c=VALUE" (VALUE a YAML scalar: "1.55m", "0.5", "roof"). Creates missing map keys;
 * a path through a scalar or a sequence is an error. Sequence items are addressed by index
 * ("a.list.0.x"). The value's origin in messages is "--set a.b.c". */
int rs_config_set(rs_config *config, const char *assignment, char *err, size_t errlen);

/* Replaces the scalar at key_path ("vehicle") by the YAML file it names, read relative to the
 * directory of the file that named it (absolute paths as they are). Nodes from the included file
 * carry its name and lines. Absent key or a map already there: nothing to do, 0. */
int rs_config_include(rs_config *config, const char *key_path, char *err, size_t errlen);

const rs_config_node *rs_config_root(const rs_config *config);
const char *rs_config_name(const rs_config *config);   /* the file name given */

rs_config_node_type rs_config_type(const rs_config_node *node);
int rs_config_line(const rs_config_node *node);        /* 1-based; 0 for a --set value */
const char *rs_config_file(const rs_config_node *node); /* the file it came from, or "--set" */
const char *rs_config_path(const rs_config_node *node); /* "vehicle.parts.roof"; "" for root */
const char *rs_config_scalar(const rs_config_node *node); /* NULL unless a scalar */
int rs_config_length(const rs_config_node *node);       /* items of a sequence or keys of a map */
const rs_config_node *rs_config_item(const rs_config_node *node, int index);  /* sequence item */
const char *rs_config_key(const rs_config_node *map, int index);               /* map's index-th key */
const rs_config_node *rs_config_value(const rs_config_node *map, int index);   /* its value */

/* Reading with checks. Zero-initialise, then set `config`. */
typedef struct rs_config_reader {
    rs_config *config;
    bool failed;
    char error[512];
} rs_config_reader;

/* Records the first error: "FILE:LINE: PATH: message" (FILE the node's own file; for a --set
 * value "--set PATH: message"). node may be NULL (then the document's name alone). */
void rs_config_fail(rs_config_reader *reader, const rs_config_node *node, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* The value of `key` in `map` (NULL if absent; an error if `required`). Marks the key as asked
 * for whether or not it is there, so an absent optional key still counts as a valid path.
 * `map` NULL means the root. A present value of another type is an error. */
const rs_config_node *rs_config_get(rs_config_reader *reader, const rs_config_node *map,
                                    const char *key, rs_config_node_type type, bool required);

/* The dimension a getter read `path` in as a number ("launch.speed": RS_DIM_SPEED; a
 * dimensionless value or an integer: RS_DIM_NONE), present or not, once a reader has read
 * config: 0 and *dim; 1 when a getter asked for path but not as a number (text, a choice, a
 * flag, a map or a sequence); -1 when none asked for it. What a batch checks a --vary's units
 * against before any run. */
int rs_config_path_dimension(const rs_config *config, const char *path, rs_dimension *dim);

/* Typed getters: absent and not required -> fallback. */
double rs_config_quantity(rs_config_reader *reader, const rs_config_node *map, const char *key,
                          rs_dimension dim, double fallback, bool required);
/* The same, also requiring lo <= value <= hi (use -INFINITY/INFINITY for open ends). */
double rs_config_quantity_in(rs_config_reader *reader, const rs_config_node *map, const char *key,
                             rs_dimension dim, double fallback, bool required, double lo,
                             double hi);
/* > 0 */
double rs_config_positive(rs_config_reader *reader, const rs_config_node *map, const char *key,
                          rs_dimension dim, double fallback, bool required);
const char *rs_config_string(rs_config_reader *reader, const rs_config_node *map,
                             const char *key, const char *fallback, bool required);
/* One of choices[] (NULL-terminated); returns its index, or fallback_index when absent. */
int rs_config_choice(rs_config_reader *reader, const rs_config_node *map, const char *key,
                     const char *const *choices, int fallback_index, bool required);
bool rs_config_bool(rs_config_reader *reader, const rs_config_node *map, const char *key,
                    bool fallback);
int rs_config_integer(rs_config_reader *reader, const rs_config_node *map, const char *key,
                      int fallback, bool required, int lo, int hi);
/* A scalar node read as a quantity (sequence items, e.g. a vertex [x, y, z]). */
double rs_config_node_quantity(rs_config_reader *reader, const rs_config_node *node,
                               rs_dimension dim);
/* Marks every key below node as asked for (for a section a loader reads wholesale). */
void rs_config_mark_used(rs_config_node *node);

/* After loading: any key present (from the file or --set) that no getter asked for is an error
 * naming where it is and up to three nearest valid paths. 0 if none. */
int rs_config_check_unused(rs_config_reader *reader);

#endif
