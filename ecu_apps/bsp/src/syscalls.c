/* newlib system calls for a bare-metal vECU: stdout/stderr → UART0, exit → system controller, a heap from the
 * end of the image to the end of RAM. Everything else answers as a system without files would. */
#include <errno.h>
#include <stdint.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <sys/times.h>

#include "bsp/bsp.h"

#undef errno
extern int errno;

extern char __heap_start[]; /* linker script: first byte after the image (stacks included) */
extern char __ram_end[];    /* linker script: default end of RAM when the VP does not say */

int _write(int fd, const char* buf, int len)
{
    if (fd != 1 && fd != 2) {
        errno = EBADF;
        return -1;
    }
    uart_write(buf, (size_t)len);
    return len;
}

int _read(int fd, char* buf, int len)
{
    if (fd != 0) {
        errno = EBADF;
        return -1;
    }
    int n = 0;
    while (n < len) {
        const int c = uart_getc();
        if (c < 0) break;
        buf[n++] = (char)c;
    }
    return n;
}

void* _sbrk(ptrdiff_t incr)
{
    static char* brk = __heap_start;
    const uint32_t ram = sysctrl_ram_size();
    char* limit = ram ? (char*)(uintptr_t)ram : __ram_end;
    if (incr > limit - brk) {
        errno = ENOMEM;
        return (void*)-1;
    }
    char* old = brk;
    brk += incr;
    return old;
}

void _exit(int code)
{
    sysctrl_exit((uint32_t)code);
}

int _close(int fd)
{
    (void)fd;
    return -1;
}
int _fstat(int fd, struct stat* st)
{
    (void)fd;
    st->st_mode = S_IFCHR; /* a terminal: stdout is line buffered */
    return 0;
}
int _isatty(int fd) { return fd >= 0 && fd <= 2; }
int _lseek(int fd, int off, int whence)
{
    (void)fd, (void)off, (void)whence;
    return 0;
}
int _open(const char* path, int flags, int mode)
{
    (void)path, (void)flags, (void)mode;
    errno = ENOENT;
    return -1;
}
int _getpid(void) { return 1; }
int _kill(int pid, int sig)
{
    (void)pid, (void)sig;
    errno = EINVAL;
    return -1;
}
int _gettimeofday(struct timeval* tv, void* tz)
{
    (void)tz;
    const uint64_t ns = sysctrl_time_ns();
    tv->tv_sec = (time_t)(ns / 1000000000u);
    tv->tv_usec = (suseconds_t)((ns % 1000000000u) / 1000u);
    return 0;
}
clock_t _times(struct tms* t)
{
    const clock_t c = (clock_t)(sysctrl_time_ns() / 10000000u); /* CLK_TCK 100 */
    t->tms_utime = c;
    t->tms_stime = t->tms_cutime = t->tms_cstime = 0;
    return c;
}
int _unlink(const char* path)
{
    (void)path;
    errno = ENOENT;
    return -1;
}
int _link(const char* a, const char* b)
{
    (void)a, (void)b;
    errno = EMLINK;
    return -1;
}
int _stat(const char* path, struct stat* st)
{
    (void)path;
    st->st_mode = S_IFCHR;
    return 0;
}
