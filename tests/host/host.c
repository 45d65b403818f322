/* A minimal native FMI 2.0 Co-Simulation host for the ASST FMU.
 *
 *   host SO_PATH MODEL_DESCRIPTION_XML [simulate | cycles N]
 *
 * simulate : the Figure 7 scenario (Table 2 parameters, the loading of Section 4:
 *            Phi_t = pi t, U_t = 0, W_b = 1e4 (8 + sin 2 pi t), T_b = 1e3 (8 + sin 2 pi t)),
 *            0..5 s at 1 ms, every output checked finite after every step; also a get/set/
 *            serialize/deserialize of the FMU state and a reset, so that every allocation path
 *            runs under valgrind.
 * cycles N : N instantiate / initialize / 10 steps / free cycles; prints the resident set size
 *            (from /proc/self/statm) after a warm-up and at the end.
 *
 * The host knows the FMU only by its modelDescription.xml (GUID and value references), like any
 * importer.  Exit status 0 when all went well.
 */
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2_calls.h"

static int g_errors = 0;
static long g_messages = 0;

static void logger(void *env, const char *instance, fmi2Status status, const char *category, const char *message,
                   ...) {
    char buf[4096];
    va_list ap;
    va_start(ap, message);
    vsnprintf(buf, sizeof buf, message ? message : "<NULL>", ap);
    va_end(ap);
    g_messages++;
    if (env != (void *)&g_errors) {
        fprintf(stderr, "host: logger got a foreign componentEnvironment %p\n", env);
        g_errors++;
    }
    if (!category) {
        fprintf(stderr, "host: logger got a NULL category\n");
        g_errors++;
    }
    if (status >= 2) fprintf(stderr, "host: [%s] %s status=%d: %s\n", category, instance, status, buf);
}

static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc(n + 1);
    if (fread(s, 1, n, f) != (size_t)n) n = 0;
    s[n] = 0;
    fclose(f);
    return s;
}

/* The value of attribute `key` inside the tag that starts at `tag`, copied into out. */
static int tag_attr(const char *tag, const char *key, char *out, size_t cap) {
    const char *end = strchr(tag, '>');
    char pat[64];
    snprintf(pat, sizeof pat, " %s=\"", key);
    const char *p = strstr(tag, pat);
    if (!p || (end && p > end)) return 0;
    p += strlen(pat);
    const char *q = strchr(p, '"');
    size_t n = (size_t)(q - p) < cap - 1 ? (size_t)(q - p) : cap - 1;
    memcpy(out, p, n);
    out[n] = 0;
    return 1;
}

static fmi2ValueReference vr_of(const char *xml, const char *name) {
    char pat[128], buf[32];
    snprintf(pat, sizeof pat, "name=\"%s\"", name);
    const char *p = strstr(xml, pat);
    if (!p) {
        fprintf(stderr, "host: no variable %s\n", name);
        exit(2);
    }
    while (p > xml && *p != '<') p--;
    if (!tag_attr(p, "valueReference", buf, sizeof buf)) exit(2);
    return (fmi2ValueReference)strtoul(buf, NULL, 10);
}

/* Every ScalarVariable with the given causality whose type element is `type` ("Real"/"Integer"). */
static size_t vrs_of(const char *xml, const char *causality, const char *type, fmi2ValueReference *out, size_t cap) {
    size_t n = 0;
    const char *p = xml;
    char buf[64];
    while ((p = strstr(p, "<ScalarVariable")) && n < cap) {
        if (tag_attr(p, "causality", buf, sizeof buf) && strcmp(buf, causality) == 0) {
            const char *child = strchr(strchr(p, '>') + 1, '<') + 1;
            if (strncmp(child, type, strlen(type)) == 0 && tag_attr(p, "valueReference", buf, sizeof buf))
                out[n++] = (fmi2ValueReference)strtoul(buf, NULL, 10);
        }
        p++;
    }
    return n;
}

static long rss_pages(void) {
    long size = 0, resident = 0;
    FILE *f = fopen("/proc/self/statm", "r");
    if (f) {
        if (fscanf(f, "%ld %ld", &size, &resident) != 2) resident = 0;
        fclose(f);
    }
    return resident;
}

#define LOAD(var, type, name)                                                                                          \
    type var = (type)dlsym(h, name);                                                                                   \
    if (!var) {                                                                                                        \
        fprintf(stderr, "host: missing %s\n", name);                                                                   \
        return 2;                                                                                                      \
    }

#define CHECK(call)                                                                                                    \
    do {                                                                                                               \
        fmi2Status s_ = (call);                                                                                        \
        if (s_ > 1) {                                                                                                  \
            fprintf(stderr, "host: %s returned %d (line %d)\n", #call, s_, __LINE__);                                 \
            return 1;                                                                                                  \
        }                                                                                                              \
    } while (0)

int main(int argc, char **argv) {
    if (argc < 3) {
        fprintf(stderr, "usage: host SO_PATH MODEL_DESCRIPTION_XML [simulate | cycles N]\n");
        return 2;
    }
    const char *mode = argc > 3 ? argv[3] : "simulate";
    long cycles = argc > 4 ? atol(argv[4]) : 10000;
    char *xml = read_file(argv[2]);
    if (!xml) {
        fprintf(stderr, "host: cannot read %s\n", argv[2]);
        return 2;
    }
    char guid[256];
    if (!tag_attr(strstr(xml, "<fmiModelDescription"), "guid", guid, sizeof guid)) return 2;

    void *h = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        fprintf(stderr, "host: %s\n", dlerror());
        return 2;
    }
    LOAD(instantiate, instantiate_t, "fmi2Instantiate");
    LOAD(free_instance, free_instance_t, "fmi2FreeInstance");
    LOAD(setup, setup_t, "fmi2SetupExperiment");
    LOAD(enter_init, comp_t, "fmi2EnterInitializationMode");
    LOAD(exit_init, comp_t, "fmi2ExitInitializationMode");
    LOAD(terminate, comp_t, "fmi2Terminate");
    LOAD(reset, comp_t, "fmi2Reset");
    LOAD(set_real, set_real_t, "fmi2SetReal");
    LOAD(get_real, get_real_t, "fmi2GetReal");
    LOAD(get_int, get_int_t, "fmi2GetInteger");
    LOAD(do_step, do_step_t, "fmi2DoStep");
    LOAD(get_state, get_state_t, "fmi2GetFMUstate");
    LOAD(set_state, set_state_t, "fmi2SetFMUstate");
    LOAD(free_state, free_state_t, "fmi2FreeFMUstate");
    LOAD(ser_size, ser_size_t, "fmi2SerializedFMUstateSize");
    LOAD(ser, ser_t, "fmi2SerializeFMUstate");
    LOAD(deser, deser_t, "fmi2DeSerializeFMUstate");
    LOAD(set_debug, debug_t, "fmi2SetDebugLogging");

    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, &g_errors};
    const fmi2ValueReference in[4] = {vr_of(xml, "Phi_t"), vr_of(xml, "U_t"), vr_of(xml, "W_b"), vr_of(xml, "T_b")};
    fmi2ValueReference out_r[64], out_i[16];
    size_t n_r = vrs_of(xml, "output", "Real", out_r, 64), n_i = vrs_of(xml, "output", "Integer", out_i, 16);
    double yr[64];
    int yi[16];
    const double pi = 3.14159265358979323846, dt = 1e-3;

    if (strcmp(mode, "cycles") == 0) {
        long rss0 = 0;
        for (long k = 0; k < cycles; k++) {
            if (k == cycles / 10) rss0 = rss_pages();
            fmi2Component c = instantiate("asst", 1, guid, NULL, &cb, 0, 0);
            if (!c) return 1;
            CHECK(setup(c, 0, 0.0, 0.0, 0, 0.0));
            CHECK(enter_init(c));
            CHECK(exit_init(c));
            for (int i = 0; i < 10; i++) {
                double t = i * dt, u[4] = {pi * t, 0.0, 1e4 * (8 + sin(2 * pi * t)), 1e3 * (8 + sin(2 * pi * t))};
                CHECK(set_real(c, in, 4, u));
                CHECK(do_step(c, t, dt, 1));
                CHECK(get_real(c, out_r, n_r, yr));
            }
            void *st = NULL;
            CHECK(get_state(c, &st));
            CHECK(free_state(c, &st));
            CHECK(terminate(c));
            free_instance(c);
        }
        long rss1 = rss_pages();
        printf("cycles=%ld rss_after_warmup_pages=%ld rss_end_pages=%ld growth_pages=%ld\n", cycles, rss0, rss1,
               rss1 - rss0);
        dlclose(h);
        free(xml);
        return g_errors ? 1 : 0;
    }

    fmi2Component c = instantiate("asst", 1, guid, NULL, &cb, 0, 1);
    if (!c) {
        fprintf(stderr, "host: fmi2Instantiate returned NULL\n");
        return 1;
    }
    const char *cats[] = {"logEvents"};
    set_debug(c, 1, 1, cats);
    CHECK(setup(c, 0, 1e-6, 0.0, 1, 5.0));
    CHECK(enter_init(c));
    CHECK(exit_init(c));
    int steps = 5000, bad = 0;
    void *mid = NULL;
    double phi_b_mid = 0;
    for (int i = 0; i < steps; i++) {
        double t = i * dt, u[4] = {pi * t, 0.0, 1e4 * (8 + sin(2 * pi * t)), 1e3 * (8 + sin(2 * pi * t))};
        CHECK(set_real(c, in, 4, u));
        CHECK(do_step(c, t, dt, 1));
        CHECK(get_real(c, out_r, n_r, yr));
        CHECK(get_int(c, out_i, n_i, yi));
        for (size_t k = 0; k < n_r; k++)
            if (!isfinite(yr[k])) bad++;
        if (i == steps / 2) {
            CHECK(get_state(c, &mid));
            phi_b_mid = yr[0];
        }
    }
    printf("steps=%d real_outputs=%zu integer_outputs=%zu non_finite=%d messages=%ld final:", steps, n_r, n_i, bad,
           g_messages);
    for (size_t k = 0; k < n_r; k++) printf(" %.6g", yr[k]);
    printf(" |");
    for (size_t k = 0; k < n_i; k++) printf(" %d", yi[k]);
    printf("\n");

    /* FMU state: serialize, deserialize, restore, and step again from the middle. */
    size_t size = 0;
    CHECK(ser_size(c, mid, &size));
    char *bytes = malloc(size);
    CHECK(ser(c, mid, bytes, size));
    void *copy = NULL;
    CHECK(deser(c, bytes, size, &copy));
    CHECK(set_state(c, copy));
    CHECK(get_real(c, out_r, n_r, yr));
    if (yr[0] != phi_b_mid) {
        fprintf(stderr, "host: restored state gives %.17g, stored %.17g\n", yr[0], phi_b_mid);
        bad++;
    }
    CHECK(do_step(c, (steps / 2 + 1) * dt, dt, 1));
    free(bytes);
    CHECK(free_state(c, &copy));
    CHECK(free_state(c, &mid));
    CHECK(terminate(c));
    CHECK(reset(c));
    free_instance(c);
    dlclose(h);
    free(xml);
    return (bad || g_errors) ? 1 : 0;
}
