/* The fuzz interpreter's logger (fuzz/src/interp.rs). fmi2CallbackLogger is a C variadic, which
 * stable Rust cannot define. It formats every message as a C importer would (vsnprintf reads the
 * whole argument string) and counts lines by status in the struct that componentEnvironment
 * points to; contract violations (NULL category, a format other than "%s", a status outside the
 * enum) are counted separately and make the interpreter fail. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static int g_echo = 0;
void fuzz_logger_echo(int on) { g_echo = on; }

typedef struct {
    long total;
    long by_status[5];
    long violations;
    long bytes;
} fuzz_counts;

void fuzz_logger(void *env, const char *instance, int status, const char *category, const char *message, ...) {
    fuzz_counts *c = (fuzz_counts *)env;
    char buf[2048];
    int n = 0;
    if (message) {
        va_list ap;
        va_start(ap, message);
        n = vsnprintf(buf, sizeof buf, message, ap);
        va_end(ap);
    }
    if (!c) return;
    c->total++;
    c->bytes += n > 0 ? n : 0;
    if (status >= 0 && status <= 4)
        c->by_status[status]++;
    else
        c->violations++;
    if (!category || !message || strcmp(message, "%s") != 0 || !instance) c->violations++;
    if (g_echo) fprintf(stderr, "[fuzz log %d %s] %s\n", status, category ? category : "NULL", buf);
}
