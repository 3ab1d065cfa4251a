/* What every C host of the tests (host.c, checker.c, checker3.c) needs, whatever its FMI
 * version: loading a library and its functions, POSIX (dlopen) or Windows (LoadLibrary), and
 * a comma-separated list of value references. HOST_NAME prefixes the messages. */
#ifndef HOST_LIB_H
#define HOST_LIB_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
static inline void *lib_open(const char *path) { return (void *)LoadLibraryA(path); }
static inline void *lib_sym(void *lib, const char *name)
{
    return (void *)(uintptr_t)GetProcAddress((HMODULE)lib, name);
}
static inline int lib_close(void *lib) { return FreeLibrary((HMODULE)lib) ? 0 : 1; }
static inline const char *lib_error(void)
{
    static char text[32];
    snprintf(text, sizeof text, "Windows error %lu", (unsigned long)GetLastError());
    return text;
}
#else
#include <dlfcn.h>
static inline void *lib_open(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static inline void *lib_sym(void *lib, const char *name) { return dlsym(lib, name); }
static inline int lib_close(void *lib) { return dlclose(lib); }
static inline const char *lib_error(void) { return dlerror(); }
#endif

/* the function NAME of the library, or exit 2 */
static inline void *sym(void *lib, const char *name)
{
    void *f = lib_sym(lib, name);
    if (f == NULL) {
        fprintf(stderr, HOST_NAME ": %s not found: %s\n", name, lib_error());
        exit(2);
    }
    return f;
}

/* "1,2,3" -> vr[] (at most max), returns the count ("-" or "": none); -1 on a bad list.
 * A value reference is an unsigned 32-bit integer in FMI 2.0 and FMI 3.0 alike. */
static inline long parse_vrs(const char *text, uint32_t *vr, long max)
{
    long n = 0;
    const char *p = text;
    if (!strcmp(text, "-") || !*text) return 0;
    while (*p) {
        char *end;
        unsigned long v = strtoul(p, &end, 10);
        if (end == p || n >= max) return -1;
        vr[n++] = (uint32_t)v;
        p = *end == ',' ? end + 1 : end;
        if (*end && *end != ',') return -1;
    }
    return n;
}

#endif
