/* The logger a co-simulation master hands to every FMU instance (fmi2CallbackLogger).
 *
 * It is a C variadic whose message is a printf format, which stable Rust cannot define. This
 * function formats the message with vsnprintf, as any C importer does, and passes the text to the
 * Rust sink `cosim_log_sink` with the instance's componentEnvironment unchanged. Messages longer
 * than the buffer are cut, marked by "...".
 */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void cosim_log_sink(void *env, const char *instance, int status, const char *category, const char *text);

void cosim_logger(void *env, const char *instance, int status, const char *category, const char *message, ...) {
    char text[4096];
    if (message) {
        va_list ap;
        va_start(ap, message);
        int n = vsnprintf(text, sizeof text, message, ap);
        va_end(ap);
        if (n >= (int)sizeof text) memcpy(text + sizeof text - 4, "...", 4);
    } else {
        strcpy(text, "(no message)");
    }
    cosim_log_sink(env, instance, status, category, text);
}
