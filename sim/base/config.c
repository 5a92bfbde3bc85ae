/* Configuration documents: YAML (libyaml events) read into a tree of nodes that each remember
 * their file, line and full dotted path; --set overrides; typed getters that convert units and
 * check ranges; and a final check that every key present was asked for.
 *
 * Ownership: the rs_config owns every node, every string in them, the interned file names (one
 * per file read, kept for the config's lifetime so nodes of included files can point at them)
 * and the set of valid (asked-for) paths. No global mutable state. */
#include "sim/base/config.h"

#include "sim/base/domain.h"
#include "sim/base/error.h"
#include "sim/base/input_file.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <yaml.h>

#define SET_ORIGIN "--set"
#define MAX_DEPTH 200

typedef struct entry {
    char *key;
    const char *file; /* where the key was written: an interned name, or SET_ORIGIN */
    int line;         /* 0 for a --set key */
    bool used;        /* a getter asked for it, or rs_config_mark_used */
    rs_config_node *value;
} entry;

struct rs_config_node {
    rs_config_node_type type;
    const char *file;
    int line;
    char *path;
    char *scalar;            /* RS_CONFIG_SCALAR */
    int count, cap;          /* entries of a map or items of a sequence */
    entry *entries;          /* RS_CONFIG_MAP */
    int *index;              /* a map of more than INDEXED_MAP entries: an open-addressing hash
                              * of its keys (entry + 1, 0 empty), so that looking keys up, and
                              * the duplicate check of each key read, stay linear in the keys */
    int index_slots;
    rs_config_node **items;  /* RS_CONFIG_SEQUENCE */
};

struct rs_config {
    char *name;
    rs_config_node *root;
    char **files; /* interned file names */
    int nfiles, capfiles;
    char **valid; /* asked-for paths, in the order first asked */
    signed char *dims; /* dims[i]: the dimension valid[i] was read in as a number, or -1 */
    int nvalid, capvalid, capdims;
    int *slots; /* open-addressing hash of valid: index + 1, 0 empty */
    int nslots;
};

/* ---- small helpers ------------------------------------------------------------------------ */

static char *dup_n(const char *s, size_t n)
{
    char *p = malloc(n + 1);
    if (p == NULL)
        return NULL;
    memcpy(p, s, n);
    p[n] = '\0';
    return p;
}

static char *dup_s(const char *s)
{
    return dup_n(s, strlen(s));
}

/* "a.b" + "c" -> "a.b.c"; "" + "c" -> "c". */
static char *join_path(const char *parent, const char *key)
{
    size_t lp = strlen(parent), lk = strlen(key);
    char *p = malloc(lp + lk + 2);
    if (p == NULL)
        return NULL;
    if (lp == 0) {
        memcpy(p, key, lk + 1);
    } else {
        memcpy(p, parent, lp);
        p[lp] = '.';
        memcpy(p + lp + 1, key, lk + 1);
    }
    return p;
}

static char *join_index(const char *parent, int index)
{
    char buf[24];
    snprintf(buf, sizeof buf, "%d", index);
    return join_path(parent, buf);
}

static const char *type_name(rs_config_node_type type)
{
    switch (type) {
    case RS_CONFIG_SCALAR:
        return "scalar";
    case RS_CONFIG_MAP:
        return "map";
    case RS_CONFIG_SEQUENCE:
        return "sequence";
    }
    return "node";
}

static bool from_set(const rs_config_node *node)
{
    return node != NULL && strcmp(node->file, SET_ORIGIN) == 0;
}

/* ---- nodes -------------------------------------------------------------------------------- */

static rs_config_node *node_new(rs_config_node_type type, const char *file, int line,
                                const char *path)
{
    rs_config_node *n = calloc(1, sizeof *n);
    if (n == NULL)
        return NULL;
    n->type = type;
    n->file = file;
    n->line = line;
    n->path = dup_s(path);
    if (n->path == NULL) {
        free(n);
        return NULL;
    }
    return n;
}

static void node_free(rs_config_node *n)
{
    if (n == NULL)
        return;
    free(n->index);
    if (n->type == RS_CONFIG_MAP) {
        for (int i = 0; i < n->count; i++) {
            free(n->entries[i].key);
            node_free(n->entries[i].value);
        }
        free(n->entries);
    } else if (n->type == RS_CONFIG_SEQUENCE) {
        for (int i = 0; i < n->count; i++)
            node_free(n->items[i]);
        free(n->items);
    }
    free(n->scalar);
    free(n->path);
    free(n);
}

#define INDEXED_MAP 16

static uint64_t key_hash(const char *s)
{
    uint64_t h = 1469598103934665603ull; /* FNV-1a */
    for (; *s; s++) {
        h ^= (unsigned char)*s;
        h *= 1099511628211ull;
    }
    return h;
}

static void index_insert(int *slots, int nslots, const entry *entries, int i)
{
    size_t s = (size_t)(key_hash(entries[i].key) & (uint64_t)(nslots - 1));
    while (slots[s] != 0)
        s = (s + 1) & (size_t)(nslots - 1);
    slots[s] = i + 1;
}

/* (Re)builds a map's key index at a load of at most one half; -1 if out of memory (the map
 * keeps no index then and is searched linearly). Called only while a config is being built,
 * never by a lookup: a source config is read by many threads at once. */
static int index_build(rs_config_node *map)
{
    int nslots = 64;
    while (nslots < 2 * map->count + 2)
        nslots *= 2;
    int *slots = calloc((size_t)nslots, sizeof *slots);
    free(map->index);
    map->index = slots;
    map->index_slots = slots != NULL ? nslots : 0;
    if (slots == NULL)
        return -1;
    for (int i = 0; i < map->count; i++)
        index_insert(slots, nslots, map->entries, i);
    return 0;
}

/* Keeps the index of a map that just got its last entry. */
static void index_added(rs_config_node *map)
{
    if (map->count <= INDEXED_MAP)
        return;
    if (map->index == NULL || 2 * map->count + 2 > map->index_slots)
        index_build(map);
    else
        index_insert(map->index, map->index_slots, map->entries, map->count - 1);
}

static int grow(void **array, int *cap, int need, size_t size)
{
    if (need <= *cap)
        return 0;
    int c = *cap > 0 ? *cap * 2 : 4;
    while (c < need)
        c *= 2;
    void *p = realloc(*array, (size_t)c * size);
    if (p == NULL)
        return -1;
    *array = p;
    *cap = c;
    return 0;
}

/* Takes ownership of key (on failure too) and value (only on success). */
static int map_add(rs_config_node *map, char *key, const char *file, int line,
                   rs_config_node *value)
{
    if (grow((void **)&map->entries, &map->cap, map->count + 1, sizeof(entry)) != 0) {
        free(key);
        return -1;
    }
    map->entries[map->count++] = (entry){key, file, line, false, value};
    index_added(map);
    return 0;
}

static int seq_add(rs_config_node *seq, rs_config_node *item)
{
    if (grow((void **)&seq->items, &seq->cap, seq->count + 1, sizeof(rs_config_node *)) != 0)
        return -1;
    seq->items[seq->count++] = item;
    return 0;
}

static entry *map_find(const rs_config_node *map, const char *key)
{
    if (map == NULL || map->type != RS_CONFIG_MAP)
        return NULL;
    if (map->index != NULL) {
        int mask = map->index_slots - 1;
        for (size_t s = (size_t)(key_hash(key) & (uint64_t)mask); map->index[s] != 0;
             s = (s + 1) & (size_t)mask)
            if (strcmp(map->entries[map->index[s] - 1].key, key) == 0)
                return &map->entries[map->index[s] - 1];
        return NULL;
    }
    for (int i = 0; i < map->count; i++)
        if (strcmp(map->entries[i].key, key) == 0)
            return &map->entries[i];
    return NULL;
}

/* ---- the config --------------------------------------------------------------------------- */

/* The one copy of a file name for this config. */
static const char *intern_file(rs_config *cfg, const char *name)
{
    for (int i = 0; i < cfg->nfiles; i++)
        if (strcmp(cfg->files[i], name) == 0)
            return cfg->files[i];
    if (grow((void **)&cfg->files, &cfg->capfiles, cfg->nfiles + 1, sizeof(char *)) != 0)
        return NULL;
    char *copy = dup_s(name);
    if (copy == NULL)
        return NULL;
    cfg->files[cfg->nfiles++] = copy;
    return copy;
}

static uint64_t hash_str(const char *s)
{
    uint64_t h = 1469598103934665603ull; /* FNV-1a */
    for (; *s; s++) {
        h ^= (unsigned char)*s;
        h *= 1099511628211ull;
    }
    return h;
}

static int valid_rehash(rs_config *cfg, int nslots)
{
    int *slots = calloc((size_t)nslots, sizeof *slots);
    if (slots == NULL)
        return -1;
    for (int i = 0; i < cfg->nvalid; i++) {
        size_t s = (size_t)(hash_str(cfg->valid[i]) % (uint64_t)nslots);
        while (slots[s] != 0)
            s = (s + 1) % (size_t)nslots;
        slots[s] = i + 1;
    }
    free(cfg->slots);
    cfg->slots = slots;
    cfg->nslots = nslots;
    return 0;
}

/* The index of path in valid, or -1. */
static int valid_find(const rs_config *cfg, const char *path)
{
    if (cfg->nslots == 0)
        return -1;
    size_t s = (size_t)(hash_str(path) % (uint64_t)cfg->nslots);
    while (cfg->slots[s] != 0) {
        if (strcmp(cfg->valid[cfg->slots[s] - 1], path) == 0)
            return cfg->slots[s] - 1;
        s = (s + 1) % (size_t)cfg->nslots;
    }
    return -1;
}

/* Records path (owned by the caller) as asked for; its index in valid, or -1 out of memory. */
static int valid_add(rs_config *cfg, const char *path)
{
    int found = valid_find(cfg, path);
    if (found >= 0)
        return found;
    if ((cfg->nvalid + 1) * 2 > cfg->nslots &&
        valid_rehash(cfg, cfg->nslots > 0 ? cfg->nslots * 2 : 64) != 0)
        return -1;
    if (grow((void **)&cfg->valid, &cfg->capvalid, cfg->nvalid + 1, sizeof(char *)) != 0 ||
        grow((void **)&cfg->dims, &cfg->capdims, cfg->nvalid + 1, sizeof(signed char)) != 0)
        return -1;
    char *copy = dup_s(path);
    if (copy == NULL)
        return -1;
    cfg->valid[cfg->nvalid] = copy;
    cfg->dims[cfg->nvalid] = -1;
    size_t s = (size_t)(hash_str(path) % (uint64_t)cfg->nslots);
    while (cfg->slots[s] != 0)
        s = (s + 1) % (size_t)cfg->nslots;
    cfg->slots[s] = ++cfg->nvalid;
    return cfg->nvalid - 1;
}

void rs_config_free(rs_config *config)
{
    if (config == NULL)
        return;
    node_free(config->root);
    for (int i = 0; i < config->nfiles; i++)
        free(config->files[i]);
    free(config->files);
    for (int i = 0; i < config->nvalid; i++)
        free(config->valid[i]);
    free(config->valid);
    free(config->dims);
    free(config->slots);
    free(config->name);
    free(config);
}

/* ---- parsing ------------------------------------------------------------------------------ */

typedef struct parse_ctx {
    yaml_parser_t parser;
    const char *file;  /* interned name, or SET_ORIGIN */
    const char *where; /* prefix of messages: the file name, or "--set PATH" */
    bool set_value;    /* a --set flow value: lines are 0 */
    char *err;
    size_t errlen;
} parse_ctx;

static int mark_line(const parse_ctx *c, yaml_mark_t mark)
{
    return c->set_value ? 0 : (int)mark.line + 1;
}

/* "FILE:LINE: message", or "--set PATH: message" for a --set value. */
static int parse_fail(parse_ctx *c, yaml_mark_t mark, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static int parse_fail(parse_ctx *c, yaml_mark_t mark, const char *fmt, ...)
{
    char msg[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (c->set_value)
        rs_error(c->err, c->errlen, "%s: %s", c->where, msg);
    else
        rs_error(c->err, c->errlen, "%s:%d: %s", c->where, (int)mark.line + 1, msg);
    return -1;
}

static int next_event(parse_ctx *c, yaml_event_t *ev)
{
    if (yaml_parser_parse(&c->parser, ev))
        return 0;
    const char *problem = c->parser.problem != NULL ? c->parser.problem
                          : c->parser.error == YAML_MEMORY_ERROR ? "out of memory"
                                                                 : "unknown error";
    if (c->parser.context != NULL && !c->set_value)
        return parse_fail(c, c->parser.problem_mark, "YAML error: %s (%s started on line %d)",
                          problem, c->parser.context, (int)c->parser.context_mark.line + 1);
    if (c->parser.context != NULL)
        return parse_fail(c, c->parser.problem_mark, "YAML error: %s (%s)", problem,
                          c->parser.context);
    return parse_fail(c, c->parser.problem_mark, "YAML error: %s", problem);
}

static int out_of_memory(parse_ctx *c)
{
    rs_error(c->err, c->errlen, "%s: out of memory", c->where);
    return -1;
}

/* An anchor or an alias: refused (a value that stands for another would confuse the paths). */
static int check_anchor(parse_ctx *c, const yaml_event_t *ev)
{
    const yaml_char_t *anchor = NULL;
    switch (ev->type) {
    case YAML_ALIAS_EVENT:
        return parse_fail(c, ev->start_mark, "aliases (*%s) are not supported",
                          (const char *)ev->data.alias.anchor);
    case YAML_SCALAR_EVENT:
        anchor = ev->data.scalar.anchor;
        break;
    case YAML_SEQUENCE_START_EVENT:
        anchor = ev->data.sequence_start.anchor;
        break;
    case YAML_MAPPING_START_EVENT:
        anchor = ev->data.mapping_start.anchor;
        break;
    default:
        break;
    }
    if (anchor != NULL)
        return parse_fail(c, ev->start_mark, "anchors (&%s) are not supported",
                          (const char *)anchor);
    return 0;
}

static bool is_block(const yaml_event_t *ev)
{
    return (ev->type == YAML_MAPPING_START_EVENT &&
            ev->data.mapping_start.style != YAML_FLOW_MAPPING_STYLE) ||
           (ev->type == YAML_SEQUENCE_START_EVENT &&
            ev->data.sequence_start.style != YAML_FLOW_SEQUENCE_STYLE);
}

/* Builds the node whose first event is ev (which the caller deletes). */
static int parse_node(parse_ctx *c, const yaml_event_t *ev, const char *path, int depth,
                      rs_config_node **out)
{
    *out = NULL;
    if (check_anchor(c, ev) != 0)
        return -1;
    if (depth > MAX_DEPTH)
        return parse_fail(c, ev->start_mark, "nested more than %d levels deep", MAX_DEPTH);

    if (ev->type == YAML_SCALAR_EVENT) {
        rs_config_node *n = node_new(RS_CONFIG_SCALAR, c->file, mark_line(c, ev->start_mark),
                                     path);
        if (n == NULL)
            return out_of_memory(c);
        n->scalar = dup_n((const char *)ev->data.scalar.value, ev->data.scalar.length);
        if (n->scalar == NULL) {
            node_free(n);
            return out_of_memory(c);
        }
        *out = n;
        return 0;
    }
    if (ev->type != YAML_MAPPING_START_EVENT && ev->type != YAML_SEQUENCE_START_EVENT)
        return parse_fail(c, ev->start_mark, "unexpected YAML event");

    bool is_map = ev->type == YAML_MAPPING_START_EVENT;
    rs_config_node *n = node_new(is_map ? RS_CONFIG_MAP : RS_CONFIG_SEQUENCE, c->file,
                                 mark_line(c, ev->start_mark), path);
    if (n == NULL)
        return out_of_memory(c);

    for (;;) {
        yaml_event_t kev;
        if (next_event(c, &kev) != 0)
            goto fail;
        if (kev.type == YAML_MAPPING_END_EVENT || kev.type == YAML_SEQUENCE_END_EVENT) {
            yaml_event_delete(&kev);
            break;
        }
        if (!is_map) {
            char *ipath = join_index(path, n->count);
            rs_config_node *item = NULL;
            int rc = ipath != NULL ? parse_node(c, &kev, ipath, depth + 1, &item)
                                   : out_of_memory(c);
            free(ipath);
            yaml_event_delete(&kev);
            if (rc != 0)
                goto fail;
            if (seq_add(n, item) != 0) {
                node_free(item);
                out_of_memory(c);
                goto fail;
            }
            continue;
        }

        /* A map entry: a scalar key, then its value. */
        if (check_anchor(c, &kev) != 0) {
            yaml_event_delete(&kev);
            goto fail;
        }
        if (kev.type != YAML_SCALAR_EVENT) {
            parse_fail(c, kev.start_mark, "%s%skeys must be scalars, found a %s", path,
                       path[0] ? ": " : "",
                       kev.type == YAML_MAPPING_START_EVENT ? "map" : "sequence");
            yaml_event_delete(&kev);
            goto fail;
        }
        char *key = dup_n((const char *)kev.data.scalar.value, kev.data.scalar.length);
        int key_line = mark_line(c, kev.start_mark);
        yaml_mark_t key_mark = kev.start_mark;
        yaml_event_delete(&kev);
        if (key == NULL) {
            out_of_memory(c);
            goto fail;
        }
        entry *dup = map_find(n, key);
        if (dup != NULL) {
            char *kpath = join_path(path, key);
            if (c->set_value)
                parse_fail(c, key_mark, "duplicate key '%s'", kpath != NULL ? kpath : key);
            else
                parse_fail(c, key_mark, "duplicate key '%s' (first on line %d)",
                           kpath != NULL ? kpath : key, dup->line);
            free(kpath);
            free(key);
            goto fail;
        }

        yaml_event_t vev;
        if (next_event(c, &vev) != 0) {
            free(key);
            goto fail;
        }
        char *vpath = join_path(path, key);
        rs_config_node *value = NULL;
        int rc = vpath != NULL ? parse_node(c, &vev, vpath, depth + 1, &value) : out_of_memory(c);
        /* A block map or sequence under a key starts on the key's line in messages. */
        if (rc == 0 && is_block(&vev) && !c->set_value)
            value->line = key_line;
        free(vpath);
        yaml_event_delete(&vev);
        if (rc != 0) {
            free(key);
            goto fail;
        }
        if (map_add(n, key, c->file, key_line, value) != 0) {
            node_free(value);
            out_of_memory(c);
            goto fail;
        }
    }
    *out = n;
    return 0;

fail:
    node_free(n);
    return -1;
}

/* Parses one document. For a file, the root must be a non-empty map; for a --set value
 * (set_value) anything goes. */
static int parse_document(parse_ctx *c, const char *text, size_t len, const char *root_path,
                          rs_config_node **out)
{
    *out = NULL;
    if (!yaml_parser_initialize(&c->parser))
        return out_of_memory(c);
    yaml_parser_set_input_string(&c->parser, (const unsigned char *)text, len);

    int rc = -1;
    rs_config_node *root = NULL;
    yaml_event_t ev;
    bool have_ev = false;

    if (next_event(c, &ev) != 0) /* stream start */
        goto done;
    yaml_event_delete(&ev);
    if (next_event(c, &ev) != 0)
        goto done;
    have_ev = true;
    if (ev.type == YAML_STREAM_END_EVENT) {
        rs_error(c->err, c->errlen, "%s: empty document", c->where);
        goto done;
    }
    /* document start */
    yaml_event_delete(&ev);
    have_ev = false;
    if (next_event(c, &ev) != 0)
        goto done;
    have_ev = true;
    if (parse_node(c, &ev, root_path, 0, &root) != 0)
        goto done;
    if (!c->set_value) {
        if (root->type == RS_CONFIG_SCALAR && root->scalar[0] == '\0' &&
            ev.data.scalar.style == YAML_PLAIN_SCALAR_STYLE) {
            rs_error(c->err, c->errlen, "%s: empty document", c->where);
            goto done;
        }
        if (root->type != RS_CONFIG_MAP) {
            parse_fail(c, ev.start_mark, "the document must be a map of keys, found a %s",
                       type_name(root->type));
            goto done;
        }
    }
    yaml_event_delete(&ev);
    have_ev = false;
    if (next_event(c, &ev) != 0) /* document end */
        goto done;
    yaml_event_delete(&ev);
    if (next_event(c, &ev) != 0)
        goto done;
    have_ev = true;
    if (ev.type != YAML_STREAM_END_EVENT) {
        parse_fail(c, ev.start_mark, "more than one YAML document ('---'); expected one");
        goto done;
    }
    *out = root;
    root = NULL;
    rc = 0;

done:
    if (have_ev)
        yaml_event_delete(&ev);
    node_free(root);
    yaml_parser_delete(&c->parser);
    return rc;
}

static int parse_text(const char *file, const char *text, size_t len,
                      const char *root_path, rs_config_node **out, char *err, size_t errlen)
{
    parse_ctx c;
    memset(&c, 0, sizeof c);
    c.file = file;
    c.where = file;
    c.err = err;
    c.errlen = errlen;
    return parse_document(&c, text, len, root_path, out);
}

/* Reads a whole file. NULL with err on failure. */
static char *read_file(const char *path, size_t *len, char *err, size_t errlen)
{
    FILE *f = rs_open_regular_file(path, RS_MAX_CONFIG_BYTES, "RS_MAX_CONFIG_BYTES", err,
                                   errlen);
    if (f == NULL)
        return NULL;
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    while (buf != NULL) {
        if (n == cap) {
            char *p = realloc(buf, cap * 2);
            if (p == NULL) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = p;
            cap *= 2;
        }
        size_t got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (got == 0 || n > RS_MAX_CONFIG_BYTES) /* a file that grew while being read */
            break;
    }
    if (buf == NULL) {
        fclose(f);
        rs_error(err, errlen, "%s: out of memory", path);
        return NULL;
    }
    if (ferror(f)) {
        rs_error(err, errlen, "%s: cannot read: %s", path, strerror(errno));
        fclose(f);
        free(buf);
        return NULL;
    }
    fclose(f);
    if (n > RS_MAX_CONFIG_BYTES) {
        free(buf);
        rs_error(err, errlen, "%s: larger than RS_MAX_CONFIG_BYTES, %d bytes (docs/reliability.md)",
                 path, RS_MAX_CONFIG_BYTES);
        return NULL;
    }
    *len = n;
    return buf;
}

static rs_config *config_new(const char *name)
{
    rs_config *cfg = calloc(1, sizeof *cfg);
    if (cfg == NULL)
        return NULL;
    cfg->name = dup_s(name);
    if (cfg->name == NULL) {
        free(cfg);
        return NULL;
    }
    return cfg;
}

static int config_from_text(const char *name, const char *text, size_t len, rs_config **config,
                            char *err, size_t errlen)
{
    rs_config *cfg = config_new(name);
    const char *file = cfg != NULL ? intern_file(cfg, name) : NULL;
    if (file == NULL) {
        rs_config_free(cfg);
        rs_error(err, errlen, "%s: out of memory", name);
        return -1;
    }
    if (parse_text(file, text, len, "", &cfg->root, err, errlen) != 0) {
        rs_config_free(cfg);
        return -1;
    }
    *config = cfg;
    return 0;
}

int rs_config_parse(const char *name, const char *text, rs_config **config, char *err,
                    size_t errlen)
{
    if (config == NULL)
        return -1;
    *config = NULL;
    if (name == NULL)
        name = "(config)";
    if (text == NULL)
        text = "";
    return config_from_text(name, text, strlen(text), config, err, errlen);
}

int rs_config_load(const char *path, rs_config **config, char *err, size_t errlen)
{
    if (config == NULL)
        return -1;
    *config = NULL;
    if (path == NULL) {
        rs_error(err, errlen, "no configuration file given");
        return -1;
    }
    size_t len = 0;
    char *text = read_file(path, &len, err, errlen);
    if (text == NULL)
        return -1;
    int rc = config_from_text(path, text, len, config, err, errlen);
    free(text);
    return rc;
}

/* ---- cloning ------------------------------------------------------------------------------ */

/* The clone's copy of a node's or key's file: the interned name at the same index, or
 * SET_ORIGIN (a literal, shared). Only reads src. */
static const char *clone_file(const rs_config *src, rs_config *dst, const char *file)
{
    for (int i = 0; i < src->nfiles; i++)
        if (src->files[i] == file)
            return dst->files[i];
    if (file == NULL || strcmp(file, SET_ORIGIN) == 0)
        return file;
    return intern_file(dst, file); /* not expected: every other name is interned */
}

/* A deep copy of node n of src, its file names those of dst. NULL if out of memory (nothing
 * left allocated). Only reads src and n. */
static rs_config_node *clone_node(const rs_config *src, rs_config *dst, const rs_config_node *n)
{
    const char *file = clone_file(src, dst, n->file);
    if (file == NULL && n->file != NULL)
        return NULL;
    rs_config_node *c = node_new(n->type, file, n->line, n->path);
    if (c == NULL)
        return NULL;
    if (n->scalar != NULL && (c->scalar = dup_s(n->scalar)) == NULL)
        goto fail;
    if (n->count == 0)
        return c;
    /* c->count counts the items or entries copied so far, so node_free of a partial copy frees
     * exactly those. */
    if (n->type == RS_CONFIG_MAP) {
        c->entries = malloc((size_t)n->count * sizeof *c->entries);
        if (c->entries == NULL)
            goto fail;
        c->cap = n->count;
        for (int i = 0; i < n->count; i++) {
            const entry *e = &n->entries[i];
            const char *key_file = clone_file(src, dst, e->file);
            if (key_file == NULL && e->file != NULL)
                goto fail;
            char *key = dup_s(e->key);
            if (key == NULL)
                goto fail;
            rs_config_node *value = clone_node(src, dst, e->value);
            if (value == NULL) {
                free(key);
                goto fail;
            }
            c->entries[c->count++] = (entry){key, key_file, e->line, e->used, value};
        }
        if (c->count > INDEXED_MAP && index_build(c) != 0)
            goto fail;
    } else if (n->type == RS_CONFIG_SEQUENCE) {
        c->items = malloc((size_t)n->count * sizeof *c->items);
        if (c->items == NULL)
            goto fail;
        c->cap = n->count;
        for (int i = 0; i < n->count; i++) {
            rs_config_node *item = clone_node(src, dst, n->items[i]);
            if (item == NULL)
                goto fail;
            c->items[c->count++] = item;
        }
    }
    return c;

fail:
    node_free(c);
    return NULL;
}

rs_config *rs_config_clone(const rs_config *config)
{
    if (config == NULL)
        return NULL;
    rs_config *cfg = config_new(config->name);
    if (cfg == NULL)
        return NULL;
    /* The file names first, at the same indices, so nodes map to them by index. */
    if (config->nfiles > 0) {
        cfg->files = malloc((size_t)config->nfiles * sizeof *cfg->files);
        if (cfg->files == NULL)
            goto fail;
        cfg->capfiles = config->nfiles;
        for (int i = 0; i < config->nfiles; i++) {
            if ((cfg->files[i] = dup_s(config->files[i])) == NULL)
                goto fail;
            cfg->nfiles++;
        }
    }
    /* The asked-for paths, in the same order, and their hash slots as they are (they hold
     * indices into valid, which stay the same). */
    if (config->nvalid > 0) {
        cfg->valid = malloc((size_t)config->nvalid * sizeof *cfg->valid);
        if (cfg->valid == NULL)
            goto fail;
        cfg->capvalid = config->nvalid;
        cfg->dims = malloc((size_t)config->nvalid * sizeof *cfg->dims);
        if (cfg->dims == NULL)
            goto fail;
        cfg->capdims = config->nvalid;
        memcpy(cfg->dims, config->dims, (size_t)config->nvalid * sizeof *cfg->dims);
        for (int i = 0; i < config->nvalid; i++) {
            if ((cfg->valid[i] = dup_s(config->valid[i])) == NULL)
                goto fail;
            cfg->nvalid++;
        }
    }
    if (config->nslots > 0) {
        cfg->slots = malloc((size_t)config->nslots * sizeof *cfg->slots);
        if (cfg->slots == NULL)
            goto fail;
        memcpy(cfg->slots, config->slots, (size_t)config->nslots * sizeof *cfg->slots);
        cfg->nslots = config->nslots;
    }
    if (config->root != NULL && (cfg->root = clone_node(config, cfg, config->root)) == NULL)
        goto fail;
    return cfg;

fail:
    rs_config_free(cfg);
    return NULL;
}

/* ---- addressing by path ------------------------------------------------------------------- */

/* A whole non-negative decimal number (a sequence index). */
static bool parse_index(const char *s, int *index)
{
    if (*s == '\0')
        return false;
    long v = 0;
    for (const char *p = s; *p; p++) {
        if (*p < '0' || *p > '9')
            return false;
        v = v * 10 + (*p - '0');
        if (v > INT_MAX)
            return false;
    }
    *index = (int)v;
    return true;
}

/* The slot holding the node at a dotted path (NULL if absent or not addressable). */
static rs_config_node **find_slot(rs_config *cfg, const char *path)
{
    rs_config_node **slot = &cfg->root;
    char *copy = dup_s(path);
    if (copy == NULL)
        return NULL;
    char *save = NULL;
    for (char *part = strtok_r(copy, ".", &save); part != NULL;
         part = strtok_r(NULL, ".", &save)) {
        rs_config_node *n = *slot;
        slot = NULL;
        if (n->type == RS_CONFIG_MAP) {
            entry *e = map_find(n, part);
            if (e != NULL)
                slot = &e->value;
        } else if (n->type == RS_CONFIG_SEQUENCE) {
            int i;
            if (parse_index(part, &i) && i < n->count)
                slot = &n->items[i];
        }
        if (slot == NULL)
            break;
    }
    free(copy);
    return slot;
}

/* ---- --set -------------------------------------------------------------------------------- */

static void trim(const char **s, const char **end)
{
    while (*s < *end && (**s == ' ' || **s == '\t'))
        (*s)++;
    while (*end > *s && ((*end)[-1] == ' ' || (*end)[-1] == '\t'))
        (*end)--;
}

/* The value of a --set as a node: a flow collection ("[1, 2]", "{a: 1}") or a quoted scalar
 * ("'a b'", "\"x\"") is parsed as YAML; anything else is the plain text as given (so "30 mph",
 * "a: b" and "#1" are taken literally). Every node is from "--set", line 0. */
static int set_value_node(const char *path, const char *value, size_t len, rs_config_node **out,
                          char *err, size_t errlen)
{
    if (len > 0 && strchr("[{\"'", value[0]) != NULL) {
        char where[300];
        snprintf(where, sizeof where, "%s %s", SET_ORIGIN, path);
        parse_ctx c;
        memset(&c, 0, sizeof c);
        c.file = SET_ORIGIN;
        c.where = where;
        c.set_value = true;
        c.err = err;
        c.errlen = errlen;
        return parse_document(&c, value, len, path, out);
    }
    rs_config_node *n = node_new(RS_CONFIG_SCALAR, SET_ORIGIN, 0, path);
    if (n != NULL && (n->scalar = dup_n(value, len)) == NULL) {
        node_free(n);
        n = NULL;
    }
    if (n == NULL) {
        rs_error(err, errlen, "%s %s: out of memory", SET_ORIGIN, path);
        return -1;
    }
    *out = n;
    return 0;
}

static bool has_empty_component(const char *p, size_t len)
{
    if (p[0] == '.' || p[len - 1] == '.')
        return true;
    for (size_t i = 1; i < len; i++)
        if (p[i] == '.' && p[i - 1] == '.')
            return true;
    return false;
}

/* "FILE:LINE" or "--set" for messages. */
static void origin(const rs_config_node *n, char *buf, size_t len)
{
    if (from_set(n))
        snprintf(buf, len, "%s", SET_ORIGIN);
    else
        snprintf(buf, len, "%s:%d", n->file, n->line);
}

int rs_config_set(rs_config *config, const char *assignment, char *err, size_t errlen)
{
    if (config == NULL || config->root == NULL || assignment == NULL) {
        rs_error(err, errlen, "--set: nothing to set");
        return -1;
    }
    const char *eq = strchr(assignment, '=');
    if (eq == NULL) {
        rs_error(err, errlen, "--set '%s': expected KEY=VALUE (e.g. launch.speed=30mph)",
                assignment);
        return -1;
    }
    const char *ps = assignment, *pe = eq, *vs = eq + 1, *ve = eq + 1 + strlen(eq + 1);
    trim(&ps, &pe);
    trim(&vs, &ve);
    if (ps == pe) {
        rs_error(err, errlen, "--set '%s': empty key path before '='", assignment);
        return -1;
    }
    size_t plen = (size_t)(pe - ps);
    if (has_empty_component(ps, plen)) {
        rs_error(err, errlen, "--set '%s': empty component in the key path", assignment);
        return -1;
    }
    char *full = dup_n(ps, plen);  /* for messages */
    char *parts = dup_n(ps, plen); /* cut up by strtok_r */
    char *so_far = dup_s("");      /* the path of the node we are in */
    rs_config_node *value = NULL;
    int rc = -1;
    if (full == NULL || parts == NULL || so_far == NULL) {
        rs_error(err, errlen, "--set '%s': out of memory", assignment);
        goto done;
    }
    if (set_value_node(full, vs, (size_t)(ve - vs), &value, err, errlen) != 0)
        goto done;

    rs_config_node *cur = config->root;
    char *save = NULL;
    char where[300];
    for (char *part = strtok_r(parts, ".", &save); part != NULL;) {
        char *next = strtok_r(NULL, ".", &save);
        char *child_path = join_path(so_far, part);
        if (child_path == NULL) {
            rs_error(err, errlen, "--set %s: out of memory", full);
            goto done;
        }
        rs_config_node **slot = NULL;
        if (cur->type == RS_CONFIG_SEQUENCE) {
            int i;
            origin(cur, where, sizeof where);
            if (!parse_index(part, &i)) {
                rs_error(err, errlen, "--set %s: '%s' is a sequence (%s), expected an item "
                        "index, found '%s'", full, so_far, where, part);
                free(child_path);
                goto done;
            }
            if (i >= cur->count) {
                rs_error(err, errlen, "--set %s: index %d is out of range: '%s' (%s) has %d "
                        "item%s", full, i, so_far, where, cur->count,
                        cur->count == 1 ? "" : "s");
                free(child_path);
                goto done;
            }
            slot = &cur->items[i];
        } else {
            entry *e = map_find(cur, part);
            if (e == NULL) {
                rs_config_node *fresh =
                    next == NULL ? value : node_new(RS_CONFIG_MAP, SET_ORIGIN, 0, child_path);
                char *key = fresh != NULL ? dup_s(part) : NULL;
                if (key == NULL || map_add(cur, key, SET_ORIGIN, 0, fresh) != 0) {
                    if (fresh != value)
                        node_free(fresh);
                    rs_error(err, errlen, "--set %s: out of memory", full);
                    free(child_path);
                    goto done;
                }
                e = &cur->entries[cur->count - 1];
                if (next == NULL)
                    value = NULL; /* now in the tree */
            }
            slot = &e->value;
        }
        if (next == NULL) {
            if (value != NULL) { /* replaces what was there */
                node_free(*slot);
                *slot = value;
                value = NULL;
            }
            free(child_path);
            rc = 0;
            break;
        }
        if ((*slot)->type == RS_CONFIG_SCALAR) {
            origin(*slot, where, sizeof where);
            rs_error(err, errlen, "--set %s: '%s' is a scalar (%s), there is nothing below it",
                    full, child_path, where);
            free(child_path);
            goto done;
        }
        cur = *slot;
        free(so_far);
        so_far = child_path;
        part = next;
    }

done:
    free(full);
    free(parts);
    free(so_far);
    node_free(value);
    return rc;
}

/* ---- include ------------------------------------------------------------------------------ */

/* name relative to the directory of `from` (a file name, or SET_ORIGIN: the current directory). */
static char *resolve_relative(const char *from, const char *name)
{
    const char *slash = strrchr(from, '/');
    if (name[0] == '/' || slash == NULL || strcmp(from, SET_ORIGIN) == 0)
        return dup_s(name);
    size_t dl = (size_t)(slash - from) + 1, nl = strlen(name);
    char *p = malloc(dl + nl + 1);
    if (p == NULL)
        return NULL;
    memcpy(p, from, dl);
    memcpy(p + dl, name, nl + 1);
    return p;
}

int rs_config_include(rs_config *config, const char *key_path, char *err, size_t errlen)
{
    if (config == NULL || config->root == NULL || key_path == NULL || key_path[0] == '\0') {
        rs_error(err, errlen, "include: no key path given");
        return -1;
    }
    rs_config_node **slot = find_slot(config, key_path);
    if (slot == NULL || (*slot)->type == RS_CONFIG_MAP)
        return 0;
    rs_config_node *named = *slot;
    char where[300];
    if (from_set(named))
        snprintf(where, sizeof where, "%s %s", SET_ORIGIN, named->path);
    else
        snprintf(where, sizeof where, "%s:%d: %s", named->file, named->line, named->path);
    if (named->type != RS_CONFIG_SCALAR) {
        rs_error(err, errlen, "%s: expected a file name or a map, found a %s", where,
                type_name(named->type));
        return -1;
    }
    if (named->scalar[0] == '\0') {
        rs_error(err, errlen, "%s: expected a file name or a map, found nothing", where);
        return -1;
    }

    char *file = resolve_relative(named->file, named->scalar);
    if (file == NULL) {
        rs_error(err, errlen, "%s: out of memory", where);
        return -1;
    }
    char why[400];
    size_t len = 0;
    char *text = read_file(file, &len, why, sizeof why);
    if (text == NULL) {
        rs_error(err, errlen, "%s: %s", where, why);
        free(file);
        return -1;
    }
    const char *interned = intern_file(config, file);
    free(file);
    rs_config_node *root = NULL;
    int rc = -1;
    if (interned == NULL)
        rs_error(err, errlen, "%s: out of memory", where);
    else
        rc = parse_text(interned, text, len, named->path, &root, err, errlen);
    free(text);
    if (rc != 0)
        return -1;
    *slot = root;
    node_free(named);
    return 0;
}

/* ---- accessors ---------------------------------------------------------------------------- */

const rs_config_node *rs_config_root(const rs_config *config)
{
    return config != NULL ? config->root : NULL;
}

const char *rs_config_name(const rs_config *config)
{
    return config != NULL ? config->name : "";
}

rs_config_node_type rs_config_type(const rs_config_node *node)
{
    return node != NULL ? node->type : RS_CONFIG_SCALAR;
}

int rs_config_line(const rs_config_node *node)
{
    return node != NULL ? node->line : 0;
}

const char *rs_config_file(const rs_config_node *node)
{
    return node != NULL ? node->file : "";
}

const char *rs_config_path(const rs_config_node *node)
{
    return node != NULL ? node->path : "";
}

const char *rs_config_scalar(const rs_config_node *node)
{
    return node != NULL && node->type == RS_CONFIG_SCALAR ? node->scalar : NULL;
}

int rs_config_length(const rs_config_node *node)
{
    return node != NULL && node->type != RS_CONFIG_SCALAR ? node->count : 0;
}

const rs_config_node *rs_config_item(const rs_config_node *node, int index)
{
    if (node == NULL || node->type != RS_CONFIG_SEQUENCE || index < 0 || index >= node->count)
        return NULL;
    return node->items[index];
}

const char *rs_config_key(const rs_config_node *map, int index)
{
    if (map == NULL || map->type != RS_CONFIG_MAP || index < 0 || index >= map->count)
        return NULL;
    return map->entries[index].key;
}

const rs_config_node *rs_config_value(const rs_config_node *map, int index)
{
    if (map == NULL || map->type != RS_CONFIG_MAP || index < 0 || index >= map->count)
        return NULL;
    return map->entries[index].value;
}

/* ---- reading with checks ------------------------------------------------------------------ */

void rs_config_fail(rs_config_reader *reader, const rs_config_node *node, const char *fmt, ...)
{
    if (reader == NULL || reader->failed)
        return;
    char msg[sizeof reader->error];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (n < 0)
        msg[0] = '\0';
    reader->failed = true;
    if (node == NULL)
        n = snprintf(reader->error, sizeof reader->error, "%s: %s",
                     reader->config != NULL ? reader->config->name : "config", msg);
    else if (from_set(node))
        n = snprintf(reader->error, sizeof reader->error, "%s %s: %s", SET_ORIGIN, node->path,
                     msg);
    else if (node->path[0] == '\0')
        n = snprintf(reader->error, sizeof reader->error, "%s: %s", node->file, msg);
    else
        n = snprintf(reader->error, sizeof reader->error, "%s:%d: %s: %s", node->file,
                     node->line, node->path, msg);
    if (n < 0)
        reader->error[0] = '\0';
}

static const char *article(rs_config_node_type type)
{
    return type == RS_CONFIG_SCALAR ? "a scalar" : type == RS_CONFIG_MAP ? "a map" : "a sequence";
}

/* rs_config_get, also recording the dimension a number at the key is read in (dim -1: not a
 * number). */
static const rs_config_node *get_as(rs_config_reader *reader, const rs_config_node *map,
                                    const char *key, rs_config_node_type type, bool required,
                                    int dim)
{
    if (reader == NULL || reader->config == NULL || key == NULL)
        return NULL;
    if (map == NULL)
        map = reader->config->root;
    if (map == NULL)
        return NULL;
    if (map->type != RS_CONFIG_MAP) {
        rs_config_fail(reader, map, "expected a map, found %s", article(map->type));
        return NULL;
    }
    char *path = join_path(map->path, key);
    if (path != NULL) {
        int i = valid_add(reader->config, path);
        if (i >= 0 && dim >= 0)
            reader->config->dims[i] = (signed char)dim;
        free(path);
    }
    entry *e = map_find(map, key);
    if (e != NULL)
        e->used = true;
    if (reader->failed)
        return NULL;
    if (e == NULL) {
        if (required)
            rs_config_fail(reader, map, "missing key '%s'", key);
        return NULL;
    }
    if (e->value->type != type) {
        rs_config_fail(reader, e->value, "expected %s, found %s", article(type),
                       article(e->value->type));
        return NULL;
    }
    return e->value;
}

const rs_config_node *rs_config_get(rs_config_reader *reader, const rs_config_node *map,
                                    const char *key, rs_config_node_type type, bool required)
{
    return get_as(reader, map, key, type, required, -1);
}

int rs_config_path_dimension(const rs_config *config, const char *path, rs_dimension *dim)
{
    int i = config != NULL && path != NULL ? valid_find(config, path) : -1;
    if (i < 0)
        return -1;
    if (config->dims[i] < 0)
        return 1;
    *dim = (rs_dimension)config->dims[i];
    return 0;
}

static int node_to_quantity(rs_config_reader *reader, const rs_config_node *node,
                            rs_dimension dim, double *value)
{
    char why[300];
    if (rs_parse_quantity(node->scalar, dim, value, why, sizeof why) != 0) {
        rs_config_fail(reader, node, "%s", why);
        return -1;
    }
    return 0;
}

double rs_config_quantity(rs_config_reader *reader, const rs_config_node *map, const char *key,
                          rs_dimension dim, double fallback, bool required)
{
    const rs_config_node *n = get_as(reader, map, key, RS_CONFIG_SCALAR, required, (int)dim);
    double v;
    if (n == NULL || node_to_quantity(reader, n, dim, &v) != 0)
        return fallback;
    return v;
}

/* A bound in the dimension's SI output unit: "0", "1.5 m", "90 deg". */
static void format_bound(double si, rs_dimension dim, char *buf, size_t len)
{
    const char *unit = rs_output_unit(dim, RS_UNITS_SI);
    double v = rs_to_output(si, dim, RS_UNITS_SI);
    if (v == 0.0 || unit[0] == '\0')
        snprintf(buf, len, "%g", v == 0.0 ? 0.0 : v);
    else
        snprintf(buf, len, "%g %s", v, unit);
}

static double quantity_bounded(rs_config_reader *reader, const rs_config_node *map,
                               const char *key, rs_dimension dim, double fallback, bool required,
                               double lo, double hi, bool lo_open)
{
    const rs_config_node *n = get_as(reader, map, key, RS_CONFIG_SCALAR, required, (int)dim);
    double v;
    if (n == NULL || node_to_quantity(reader, n, dim, &v) != 0)
        return fallback;
    bool ok = (lo_open ? v > lo : v >= lo) && v <= hi;
    if (ok)
        return v;
    char a[64], b[64], expected[160];
    format_bound(lo, dim, a, sizeof a);
    format_bound(hi, dim, b, sizeof b);
    if (lo_open && hi == INFINITY)
        snprintf(expected, sizeof expected, "> %s", a);
    else if (lo_open)
        snprintf(expected, sizeof expected, "> %s and <= %s", a, b);
    else if (lo == -INFINITY && hi == INFINITY)
        snprintf(expected, sizeof expected, "a finite value");
    else if (lo == -INFINITY)
        snprintf(expected, sizeof expected, "<= %s", b);
    else if (hi == INFINITY)
        snprintf(expected, sizeof expected, ">= %s", a);
    else
        snprintf(expected, sizeof expected, "between %s and %s", a, b);
    rs_config_fail(reader, n, "%s is out of range, expected %s", n->scalar, expected);
    return fallback;
}

double rs_config_quantity_in(rs_config_reader *reader, const rs_config_node *map, const char *key,
                             rs_dimension dim, double fallback, bool required, double lo,
                             double hi)
{
    return quantity_bounded(reader, map, key, dim, fallback, required, lo, hi, false);
}

double rs_config_positive(rs_config_reader *reader, const rs_config_node *map, const char *key,
                          rs_dimension dim, double fallback, bool required)
{
    return quantity_bounded(reader, map, key, dim, fallback, required, 0.0, INFINITY, true);
}

const char *rs_config_string(rs_config_reader *reader, const rs_config_node *map,
                             const char *key, const char *fallback, bool required)
{
    const rs_config_node *n = rs_config_get(reader, map, key, RS_CONFIG_SCALAR, required);
    return n != NULL ? n->scalar : fallback;
}

int rs_config_choice(rs_config_reader *reader, const rs_config_node *map, const char *key,
                     const char *const *choices, int fallback_index, bool required)
{
    const rs_config_node *n = rs_config_get(reader, map, key, RS_CONFIG_SCALAR, required);
    if (n == NULL || choices == NULL)
        return fallback_index;
    for (int i = 0; choices[i] != NULL; i++)
        if (strcmp(n->scalar, choices[i]) == 0)
            return i;
    char list[400];
    size_t used = 0;
    list[0] = '\0';
    for (int i = 0; choices[i] != NULL && used < sizeof list; i++) {
        int w = snprintf(list + used, sizeof list - used, "%s%s", i > 0 ? ", " : "", choices[i]);
        if (w < 0)
            break;
        used += (size_t)w;
    }
    rs_config_fail(reader, n, "unknown value '%s', expected one of: %s", n->scalar, list);
    return fallback_index;
}

bool rs_config_bool(rs_config_reader *reader, const rs_config_node *map, const char *key,
                    bool fallback)
{
    const rs_config_node *n = rs_config_get(reader, map, key, RS_CONFIG_SCALAR, false);
    if (n == NULL)
        return fallback;
    if (strcasecmp(n->scalar, "true") == 0 || strcasecmp(n->scalar, "yes") == 0)
        return true;
    if (strcasecmp(n->scalar, "false") == 0 || strcasecmp(n->scalar, "no") == 0)
        return false;
    rs_config_fail(reader, n, "'%s' is not a boolean, expected true, false, yes or no",
                   n->scalar);
    return fallback;
}

int rs_config_integer(rs_config_reader *reader, const rs_config_node *map, const char *key,
                      int fallback, bool required, int lo, int hi)
{
    const rs_config_node *n = get_as(reader, map, key, RS_CONFIG_SCALAR, required,
                                     (int)RS_DIM_NONE);
    if (n == NULL)
        return fallback;
    const char *s = n->scalar;
    while (*s == ' ' || *s == '\t')
        s++;
    const char *digits = s + (*s == '+' || *s == '-');
    char *end = NULL;
    errno = 0;
    long v = *digits >= '0' && *digits <= '9' ? strtol(s, &end, 10) : 0;
    if (end != NULL)
        while (*end == ' ' || *end == '\t')
            end++;
    if (end == NULL || *end != '\0') {
        rs_config_fail(reader, n, "'%s' is not a whole number", n->scalar);
        return fallback;
    }
    if (errno == ERANGE || v < lo || v > hi) {
        char expected[96];
        if (lo == INT_MIN && hi == INT_MAX)
            snprintf(expected, sizeof expected, "between %d and %d", INT_MIN, INT_MAX);
        else if (lo == INT_MIN)
            snprintf(expected, sizeof expected, "<= %d", hi);
        else if (hi == INT_MAX)
            snprintf(expected, sizeof expected, ">= %d", lo);
        else
            snprintf(expected, sizeof expected, "between %d and %d", lo, hi);
        rs_config_fail(reader, n, "%s is out of range, expected %s", n->scalar, expected);
        return fallback;
    }
    return (int)v;
}

double rs_config_node_quantity(rs_config_reader *reader, const rs_config_node *node,
                               rs_dimension dim)
{
    if (reader == NULL || reader->failed)
        return 0.0;
    if (node == NULL) {
        rs_config_fail(reader, NULL, "missing value");
        return 0.0;
    }
    if (node->type != RS_CONFIG_SCALAR) {
        rs_config_fail(reader, node, "expected a scalar, found %s", article(node->type));
        return 0.0;
    }
    double v;
    if (node_to_quantity(reader, node, dim, &v) != 0)
        return 0.0;
    return v;
}

void rs_config_mark_used(rs_config_node *node)
{
    if (node == NULL)
        return;
    for (int i = 0; i < node->count; i++) {
        if (node->type == RS_CONFIG_MAP) {
            node->entries[i].used = true;
            rs_config_mark_used(node->entries[i].value);
        } else if (node->type == RS_CONFIG_SEQUENCE) {
            rs_config_mark_used(node->items[i]);
        }
    }
}

/* ---- unused keys -------------------------------------------------------------------------- */

/* The first map entry below node, in file order, that nothing asked for. */
static const entry *first_unused(const rs_config_node *node)
{
    for (int i = 0; i < node->count; i++) {
        if (node->type == RS_CONFIG_MAP) {
            const entry *e = &node->entries[i];
            if (!e->used)
                return e;
            const entry *below = first_unused(e->value);
            if (below != NULL)
                return below;
        } else if (node->type == RS_CONFIG_SEQUENCE) {
            const entry *below = first_unused(node->items[i]);
            if (below != NULL)
                return below;
        }
    }
    return NULL;
}

/* Levenshtein distance; row is scratch of at least strlen(b) + 1 ints. */
/* The edit distance of a and b, or `limit` as soon as it cannot be below limit: the lengths
 * differ by that much, or a whole row is at it (the least of a row never falls in the rows
 * after it). So paths far from the nearest found so far cost little. */
static int edit_distance(const char *a, const char *b, int *row, int limit)
{
    int na = (int)strlen(a), nb = (int)strlen(b);
    if (abs(na - nb) >= limit)
        return limit;
    for (int j = 0; j <= nb; j++)
        row[j] = j;
    for (int i = 1; i <= na; i++) {
        int diag = row[0];
        row[0] = i;
        int least = i;
        for (int j = 1; j <= nb; j++) {
            int up = row[j];
            int best = diag + (a[i - 1] != b[j - 1]);
            if (up + 1 < best)
                best = up + 1;
            if (row[j - 1] + 1 < best)
                best = row[j - 1] + 1;
            row[j] = best;
            diag = up;
            if (best < least)
                least = best;
        }
        if (least >= limit)
            return limit;
    }
    return row[nb];
}

#define NEAREST 3

/* The text after the last '.', or all of it. */
static const char *leaf_name(const char *path)
{
    const char *dot = strrchr(path, '.');
    return dot ? dot + 1 : path;
}

/* The text up to the first '.': "vehicle" of "vehicle.template.track". */
static bool same_root(const char *a, const char *b)
{
    size_t la = strcspn(a, "."), lb = strcspn(b, ".");
    return la == lb && strncmp(a, b, la) == 0;
}

/* How far a typed path is from a valid one: the edit distance, except that a valid path with
 * the same root and the same last key is next to it (vehicle.track: vehicle.template.track),
 * however many levels it has in between. */
static int path_distance(const char *typed, const char *valid, int *row, int limit)
{
    if (same_root(typed, valid) && strcmp(leaf_name(typed), leaf_name(valid)) == 0)
        return 1;
    return edit_distance(typed, valid, row, limit);
}

/* " (nearest valid: a, b, c)" or "" when nothing was asked for. */
static void nearest_valid(const rs_config *cfg, const char *path, char *buf, size_t len)
{
    int best[NEAREST], dist[NEAREST], nbest = 0;
    size_t longest = 0;
    for (int i = 0; i < cfg->nvalid; i++) {
        size_t l = strlen(cfg->valid[i]);
        if (l > longest)
            longest = l;
    }
    int *row = malloc((longest + 1) * sizeof *row);
    buf[0] = '\0';
    if (row == NULL)
        return;
    for (int i = 0; i < cfg->nvalid; i++) {
        if (strcmp(cfg->valid[i], path) == 0)
            continue;
        /* Only a distance below the farthest of NEAREST found so far matters: ties keep the
         * order first asked. */
        int limit = nbest < NEAREST ? INT_MAX : dist[NEAREST - 1];
        int d = path_distance(path, cfg->valid[i], row, limit);
        int at = nbest;
        while (at > 0 && dist[at - 1] > d) /* ties keep the order first asked */
            at--;
        if (at >= NEAREST)
            continue;
        int last = nbest < NEAREST ? nbest : NEAREST - 1;
        for (int k = last; k > at; k--) {
            best[k] = best[k - 1];
            dist[k] = dist[k - 1];
        }
        best[at] = i;
        dist[at] = d;
        if (nbest < NEAREST)
            nbest++;
    }
    free(row);
    if (nbest == 0)
        return;
    size_t used = 0;
    for (int k = 0; k < nbest && used < len; k++) {
        int w = snprintf(buf + used, len - used, "%s%s", k == 0 ? " (nearest valid: " : ", ",
                         cfg->valid[best[k]]);
        if (w < 0)
            return;
        used += (size_t)w;
    }
    if (used < len)
        snprintf(buf + used, len - used, ")");
}

int rs_config_check_unused(rs_config_reader *reader)
{
    if (reader == NULL)
        return -1;
    if (reader->failed)
        return -1;
    if (reader->config == NULL || reader->config->root == NULL)
        return 0;
    const entry *e = first_unused(reader->config->root);
    if (e == NULL)
        return 0;
    const char *path = e->value->path;
    /* A --set that made the key made everything below it too: name the whole path typed. */
    const rs_config_node *leaf = e->value;
    while (strcmp(e->file, SET_ORIGIN) == 0 && leaf->type == RS_CONFIG_MAP && leaf->count == 1)
        leaf = leaf->entries[0].value;
    path = leaf->path;
    char near[400];
    nearest_valid(reader->config, path, near, sizeof near);
    int n;
    if (strcmp(e->file, SET_ORIGIN) == 0)
        n = snprintf(reader->error, sizeof reader->error, "%s %s: unknown key%s", SET_ORIGIN,
                     path, near);
    else
        n = snprintf(reader->error, sizeof reader->error, "%s:%d: unknown key '%s'%s", e->file,
                     e->line, path, near);
    if (n < 0)
        reader->error[0] = '\0';
    reader->failed = true;
    return -1;
}
