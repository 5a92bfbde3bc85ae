#include "tools/atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sim/base/error.h"

/* A device, a FIFO or a terminal: written where it is, never renamed over. */
static bool is_special_file(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && !S_ISREG(st.st_mode);
}

/* The directory part of path ("." when it has none). */
static void directory_of(const char *path, char *out, size_t size)
{
    char copy[RS_ATOMIC_PATH_MAX];
    snprintf(copy, sizeof copy, "%s", path);
    snprintf(out, size, "%s", dirname(copy));
}

static void base_of(const char *path, char *out, size_t size)
{
    char copy[RS_ATOMIC_PATH_MAX];
    snprintf(copy, sizeof copy, "%s", path);
    snprintf(out, size, "%s", basename(copy));
}

/* mkstemp makes the file 0600; an output file gets what fopen would give it. */
static void give_default_mode(int fd)
{
    mode_t mask = umask(0);
    umask(mask);
    (void)fchmod(fd, 0666 & ~mask);
}

static int start(rs_atomic_file *file, const char *path, char *err, size_t errlen)
{
    memset(file, 0, sizeof *file);
    if (strlen(path) + 32 >= sizeof file->path)
        return rs_error(err, errlen, "%s: cannot write: the path is too long", path);
    snprintf(file->path, sizeof file->path, "%s", path);
    return 0;
}

static int make_temporary(rs_atomic_file *file, char *err, size_t errlen)
{
    char dir[RS_ATOMIC_PATH_MAX], base[RS_ATOMIC_PATH_MAX];
    directory_of(file->path, dir, sizeof dir);
    base_of(file->path, base, sizeof base);
    int n = snprintf(file->temp_path, sizeof file->temp_path, "%s/.%s.tmp-XXXXXX", dir, base);
    if (n < 0 || (size_t)n >= sizeof file->temp_path)
        return rs_error(err, errlen, "%s: cannot write: the path is too long", file->path);
    int fd = mkstemp(file->temp_path);
    if (fd < 0) {
        int error = errno;
        file->temp_path[0] = '\0';
        return rs_error(err, errlen, "%s: cannot write: %s", file->path, strerror(error));
    }
    give_default_mode(fd);
    return fd;
}

int rs_atomic_open(rs_atomic_file *file, const char *path, char *err, size_t errlen)
{
    if (start(file, path, err, errlen) != 0) return -1;
    if (is_special_file(path)) {
        file->stream = fopen(path, "w");
        if (!file->stream)
            return rs_error(err, errlen, "%s: cannot write: %s", path, strerror(errno));
        return 0;
    }
    int fd = make_temporary(file, err, errlen);
    if (fd < 0) return -1;
    file->stream = fdopen(fd, "w");
    if (!file->stream) {
        int error = errno;
        close(fd);
        unlink(file->temp_path);
        return rs_error(err, errlen, "%s: cannot write: %s", path, strerror(error));
    }
    return 0;
}

int rs_atomic_open_path(rs_atomic_file *file, const char *path, char *err, size_t errlen)
{
    if (start(file, path, err, errlen) != 0) return -1;
    if (is_special_file(path)) return 0;
    int fd = make_temporary(file, err, errlen);
    if (fd < 0) return -1;
    close(fd);
    return 0;
}

int rs_atomic_open_partial(rs_atomic_file *file, const char *path, bool keep, char *err,
                           size_t errlen)
{
    if (start(file, path, err, errlen) != 0) return -1;
    if (is_special_file(path)) {   /* a device: written in place, nothing to keep */
        file->stream = fopen(path, "w");
        if (!file->stream)
            return rs_error(err, errlen, "%s: cannot write: %s", path, strerror(errno));
        return 0;
    }
    snprintf(file->temp_path, sizeof file->temp_path, "%s.partial", path);
    int fd = open(file->temp_path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) {
        int error = errno;
        file->temp_path[0] = '\0';
        return rs_error(err, errlen, "%s: cannot write (its partial file %s.partial): %s", path,
                        path, strerror(error));
    }
    const char *failed = NULL;
    if (flock(fd, LOCK_EX | LOCK_NB) != 0)
        failed = errno == EWOULDBLOCK ? "another rollsim is writing it" : strerror(errno);
    else if (!keep && ftruncate(fd, 0) != 0)
        failed = strerror(errno);
    else if (lseek(fd, 0, SEEK_END) < 0)
        failed = strerror(errno);
    else if (!(file->stream = fdopen(fd, "w")))
        failed = strerror(errno);
    if (failed) {
        close(fd);
        file->temp_path[0] = '\0';   /* not ours to remove: it may be another's */
        return rs_error(err, errlen, "%s: cannot write (its partial file %s.partial): %s", path,
                        path, failed);
    }
    return 0;
}

/* Flushes the stream: 0, or the OS error of this flush or of a write that failed before it. */
static int flush_error(FILE *stream)
{
    int earlier = errno;   /* a write that failed before, when the flush has nothing to say */
    bool failed_before = ferror(stream) != 0;
    clearerr(stream);      /* so that the flush tries what is left, and says why it fails */
    errno = 0;
    if (fflush(stream) == 0 && !failed_before) return 0;
    return errno ? errno : earlier ? earlier : EIO;
}

/* Flushes and closes the stream, and puts the temporary file's bytes on the disk. */
static int finish_writing(rs_atomic_file *file, char *err, size_t errlen)
{
    int error = 0;
    if (file->stream) {
        error = flush_error(file->stream);
        if (!error && file->temp_path[0] && fsync(fileno(file->stream)) != 0) error = errno;
        if (fclose(file->stream) != 0 && !error) error = errno ? errno : EIO;
        file->stream = NULL;
    } else if (file->temp_path[0]) {
        int fd = open(file->temp_path, O_RDONLY | O_CLOEXEC);
        if (fd < 0 || fsync(fd) != 0) error = errno;
        if (fd >= 0) close(fd);
    }
    if (error)
        return rs_error(err, errlen, "%s: write failed: %s", file->path, strerror(error));
    return 0;
}

/* After a rename, the directory entry on the disk too (best effort: not every file system
 * lets a directory be synced). */
static void sync_directory(const char *path)
{
    char dir[RS_ATOMIC_PATH_MAX];
    directory_of(path, dir, sizeof dir);
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    (void)fsync(fd);
    close(fd);
}

int rs_atomic_commit(rs_atomic_file *file, char *err, size_t errlen)
{
    if (finish_writing(file, err, errlen) != 0) {
        rs_atomic_abandon(file);
        return -1;
    }
    if (!file->temp_path[0]) return 0;
    if (rename(file->temp_path, file->path) != 0) {
        int error = errno;
        rs_atomic_abandon(file);
        return rs_error(err, errlen, "%s: cannot write: %s", file->path, strerror(error));
    }
    file->temp_path[0] = '\0';
    sync_directory(file->path);
    return 0;
}

int rs_atomic_keep(rs_atomic_file *file, char *err, size_t errlen)
{
    int status = finish_writing(file, err, errlen);
    file->temp_path[0] = '\0';
    return status;
}

void rs_atomic_abandon(rs_atomic_file *file)
{
    if (file->stream) fclose(file->stream);
    file->stream = NULL;
    if (file->temp_path[0]) unlink(file->temp_path);
    file->temp_path[0] = '\0';
}

int rs_check_stream(FILE *stream, const char *name, char *err, size_t errlen)
{
    int error = flush_error(stream);
    return error ? rs_error(err, errlen, "%s: write failed: %s", name, strerror(error)) : 0;
}
