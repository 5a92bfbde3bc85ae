#include "tools/run_dir.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "tools/atomic_file.h"

/* A name the manifest may hold: a plain file name of the directory, nothing that leads out of
 * it (a manifest someone edited must not make rollsim remove anything else). */
static bool is_plain_name(const char *name)
{
    return name[0] && name[0] != '.' && !strchr(name, '/');
}

static bool has_name(const rs_file_names *names, const char *name)
{
    for (int i = 0; i < names->count; i++)
        if (strcmp(names->name[i], name) == 0) return true;
    return false;
}

static void add_name(rs_file_names *names, const char *name)
{
    if (!is_plain_name(name) || strlen(name) >= RS_RUN_DIR_NAME_MAX || has_name(names, name) ||
        names->count == RS_RUN_DIR_MAX_FILES)
        return;
    snprintf(names->name[names->count++], RS_RUN_DIR_NAME_MAX, "%s", name);
}

static void join(char *out, size_t size, const char *dir, const char *name)
{
    snprintf(out, size, "%s/%s", dir, name);
}

static int make_directory(const char *path, const char *command, FILE *err)
{
    if (mkdir(path, 0777) == 0 || errno == EEXIST) {
        struct stat st;
        if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) return 0;
        errno = ENOTDIR;
    }
    fprintf(err, "rollsim %s: --out %s: cannot create the directory: %s\n", command, path,
            strerror(errno));
    return -1;
}

static int take_lock(rs_run_dir *dir, const char *command, FILE *err)
{
    char path[sizeof dir->path + 32];
    join(path, sizeof path, dir->path, RS_RUN_DIR_LOCK);
    dir->lock_fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (dir->lock_fd < 0) {
        fprintf(err, "rollsim %s: --out %s: cannot lock the directory: %s: %s\n", command,
                dir->path, path, strerror(errno));
        return -1;
    }
    if (flock(dir->lock_fd, LOCK_EX | LOCK_NB) == 0) return 0;
    int error = errno;
    close(dir->lock_fd);
    dir->lock_fd = -1;
    if (error == EWOULDBLOCK)
        fprintf(err, "rollsim %s: --out %s: another rollsim is writing this directory (it holds "
                     "%s); wait for it or give another directory\n", command, dir->path, path);
    else
        fprintf(err, "rollsim %s: --out %s: cannot lock the directory: %s: %s\n", command,
                dir->path, path, strerror(error));
    return -1;
}

static void read_manifest(rs_run_dir *dir)
{
    char path[sizeof dir->path + 32], line[RS_RUN_DIR_NAME_MAX + 2];
    join(path, sizeof path, dir->path, RS_RUN_DIR_MANIFEST);
    FILE *f = fopen(path, "r");
    if (!f) return;   /* none yet: a new directory, or one of an older rollsim */
    while (fgets(line, sizeof line, f)) {
        line[strcspn(line, "\n")] = '\0';
        add_name(&dir->earlier, line);
    }
    fclose(f);
}

int rs_run_dir_open(rs_run_dir *dir, const char *path, const char *command, FILE *err)
{
    memset(dir, 0, sizeof *dir);
    dir->lock_fd = -1;
    if (strlen(path) >= sizeof dir->path - RS_RUN_DIR_NAME_MAX) {
        fprintf(err, "rollsim %s: --out %s: the path is too long\n", command, path);
        return -1;
    }
    snprintf(dir->path, sizeof dir->path, "%s", path);
    if (make_directory(path, command, err) != 0 || take_lock(dir, command, err) != 0) return -1;
    read_manifest(dir);
    return 0;
}

void rs_run_dir_wrote(rs_run_dir *dir, const char *path)
{
    const char *slash = strrchr(path, '/');
    add_name(&dir->written, slash ? slash + 1 : path);
}

static int write_manifest(const rs_run_dir *dir, const rs_file_names *names, const char *command,
                          FILE *err)
{
    char path[sizeof dir->path + 32], message[RS_ATOMIC_PATH_MAX + 128];
    join(path, sizeof path, dir->path, RS_RUN_DIR_MANIFEST);
    rs_atomic_file file;
    if (rs_atomic_open(&file, path, message, sizeof message) == 0) {
        for (int i = 0; i < names->count; i++) fprintf(file.stream, "%s\n", names->name[i]);
        if (rs_atomic_commit(&file, message, sizeof message) == 0) return 0;
    }
    fprintf(err, "rollsim %s: %s\n", command, message);
    return -1;
}

/* The earlier run's files this run did not write again; a file already gone is no error. */
static void remove_stale_files(const rs_run_dir *dir)
{
    char path[sizeof dir->path + RS_RUN_DIR_NAME_MAX + 2];
    for (int i = 0; i < dir->earlier.count; i++) {
        if (has_name(&dir->written, dir->earlier.name[i])) continue;
        join(path, sizeof path, dir->path, dir->earlier.name[i]);
        struct stat st;
        if (lstat(path, &st) == 0 && S_ISREG(st.st_mode)) unlink(path);
    }
}

int rs_run_dir_close(rs_run_dir *dir, bool complete, const char *command, FILE *err)
{
    if (dir->lock_fd < 0) return 0;
    /* Both runs' files first, then the removals, then this run's alone: whenever it stops, every
     * file of rollsim's in the directory is in the manifest (a name of a file gone is harmless). */
    rs_file_names both = dir->written;
    for (int i = 0; i < dir->earlier.count; i++) add_name(&both, dir->earlier.name[i]);
    int status = write_manifest(dir, &both, command, err);
    if (status == 0 && complete) {
        remove_stale_files(dir);
        status = write_manifest(dir, &dir->written, command, err);
    }
    close(dir->lock_fd);   /* releases the lock */
    dir->lock_fd = -1;
    return status;
}
