/* The host's logger (fmi2CallbackLogger) and memory callbacks.
 *
 * The FMI 2.0 logger is a C variadic function whose message is a printf format, which stable Rust
 * cannot define: this one formats the message with vsnprintf, exactly as a C importer would, and
 * hands the raw format and the formatted text to the sink the Rust side installs, which checks
 * that the format is "%s", that the category is never NULL and that componentEnvironment comes
 * back unchanged.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void (*fmi_host_sink_t)(void *env, const char *instance, int status, const char *category,
                                const char *format, const char *text);

static fmi_host_sink_t g_sink = 0;

void fmi_host_set_sink(fmi_host_sink_t sink) { g_sink = sink; }

void fmi_host_logger(void *env, const char *instance, int status, const char *category, const char *message,
                     ...) {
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

/* Counting memory callbacks: the FMUs declare canNotUseMemoryManagementFunctions, so they must
 * never call them; the tests check that the counters stay at zero. */
static volatile long g_alloc_calls = 0;
static volatile long g_free_calls = 0;

void *fmi_host_calloc(size_t n, size_t size) {
    __sync_fetch_and_add(&g_alloc_calls, 1);
    return calloc(n, size);
}
void fmi_host_free(void *p) {
    __sync_fetch_and_add(&g_free_calls, 1);
    free(p);
}
long fmi_host_alloc_calls(void) { return g_alloc_calls; }
long fmi_host_free_calls(void) { return g_free_calls; }
