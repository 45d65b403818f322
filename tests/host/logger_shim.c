/* Test-only logger for the hostile-host tests.
 *
 * The FMI 2.0 logger is a C variadic function (fmi2CallbackLogger) whose message is a printf
 * format.  Stable Rust cannot define a variadic function, so this shim does: it formats the
 * message with vsnprintf, exactly as a C importer would, and hands the raw format and the
 * formatted text to a sink installed by the Rust test.  The test checks that the format is "%s"
 * (DESIGN.md s.4, pitfall 2), that the category is never NULL and that componentEnvironment comes
 * back unchanged.
 */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

typedef void (*shim_sink_t)(void *env, const char *instance, int status, const char *category,
                            const char *format, const char *text);

static shim_sink_t g_sink = 0;

void shim_set_sink(shim_sink_t sink) { g_sink = sink; }

void shim_logger(void *env, const char *instance, int status, const char *category, const char *message, ...) {
    char text[8192];
    if (message) {
        va_list ap;
        va_start(ap, message);
        vsnprintf(text, sizeof text, message, ap);
        va_end(ap);
    } else {
        strcpy(text, "<NULL message>");
    }
    if (g_sink) g_sink(env, instance, status, category, message, text);
}

/* Counting allocator callbacks: the FMU declares canNotUseMemoryManagementFunctions, so it must
 * never call them; the tests check the counters stay at zero. */
static volatile long g_alloc_calls = 0;
static volatile long g_free_calls = 0;
#include <stdlib.h>
void *shim_calloc(size_t n, size_t size) { __sync_fetch_and_add(&g_alloc_calls, 1); return calloc(n, size); }
void shim_free(void *p) { __sync_fetch_and_add(&g_free_calls, 1); free(p); }
long shim_alloc_calls(void) { return g_alloc_calls; }
long shim_free_calls(void) { return g_free_calls; }
