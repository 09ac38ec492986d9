/* file.c: open an input only if it is a regular file (a FIFO would block, a device never ends). */
#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "dt2.h"

/* The kind of a non-regular file, for the one-line refusal. */
static const char *dt2_file_kind(mode_t m)
{
    if (S_ISDIR(m)) return "is a directory, not a regular file";
    if (S_ISFIFO(m)) return "is a FIFO (named pipe), not a regular file";
    if (S_ISCHR(m)) return "is a character device, not a regular file";
    if (S_ISBLK(m)) return "is a block device, not a regular file";
    if (S_ISSOCK(m)) return "is a socket, not a regular file";
    return "is not a regular file";
}

FILE *dt2_fopen_input(const char *path, const char *mode, const char **why)
{
    struct stat st;
    int fd, fl;
    FILE *fp;
    static const char *none = "";
    if (why) *why = none;
    if (!path || !mode) { if (why) *why = "NULL path"; errno = EINVAL; return NULL; }
    /* O_NONBLOCK: opening a FIFO with no writer returns at once instead of waiting */
    fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) { if (why) *why = strerror(errno); return NULL; }
    if (fstat(fd, &st) != 0) {
        if (why) *why = strerror(errno);
        close(fd);
        return NULL;
    }
    if (!S_ISREG(st.st_mode)) {
        if (why) *why = dt2_file_kind(st.st_mode);
        close(fd);
        errno = EINVAL;
        return NULL;
    }
    fl = fcntl(fd, F_GETFL);
    if (fl != -1) fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
    fp = fdopen(fd, mode);
    if (!fp) { if (why) *why = strerror(errno); close(fd); }
    return fp;
}
