/* A portable FMI 2.0 Co-Simulation host that runs one experiment and prints its outputs, so that
 * the binaries of one FMU for different platforms can be compared run for run: the same C source
 * is built natively (Linux, dlopen), with mingw-w64 (Windows, LoadLibrary; run under wine) and for
 * aarch64 Linux (run under qemu-aarch64).
 *
 *   run_host LIBRARY GUID T_END H [--derivatives ORDER] [--real VR=VALUE]... [--int VR=VALUE]...
 *            [--input VR=A,C,B,W,P]...
 *            [--get-real VR,VR,...] [--get-int VR,VR,...]
 *
 * --real, --int  a Real or Integer parameter's start value, set before initialization
 * --input    an input u(t) = A + C t + B sin(W t + P), set at every communication point;
 *            with --derivatives 1 or 2 also its derivatives up to that order
 *            (fmi2SetRealInputDerivatives)
 * --get-real, --get-int  the outputs printed after initialization and after every step
 *
 * Prints one line per communication point: the time, then the Real and the Integer outputs, each
 * with 17 significant digits (enough to give a double back exactly). Exit status 0 when every call
 * returned fmi2OK, else 1 with the failing call on stderr.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
static void *open_library(const char *path) { return (void *)LoadLibraryA(path); }
static void *symbol(void *lib, const char *name) { return (void *)GetProcAddress((HMODULE)lib, name); }
#else
#include <dlfcn.h>
static void *open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(void *lib, const char *name) { return dlsym(lib, name); }
#endif

#include "fmi2_calls.h"

#define MAX_VARS 256

typedef struct {
    fmi2ValueReference vr;
    double a, c, b, w, p;
} Input;

static void logger(void *env, const char *instance, fmi2Status status, const char *category, const char *message,
                   ...) {
    va_list ap;
    (void)env;
    fprintf(stderr, "[%s] %d %s: ", instance ? instance : "?", status, category ? category : "?");
    va_start(ap, message);
    vfprintf(stderr, message, ap);
    va_end(ap);
    fputc('\n', stderr);
}

static void fail(const char *what) {
    fprintf(stderr, "run_host: %s\n", what);
    exit(1);
}

static void check(fmi2Status s, const char *call) {
    if (s != 0) {
        fprintf(stderr, "run_host: %s returned status %d\n", call, s);
        exit(1);
    }
}

static void *need(void *lib, const char *name) {
    void *f = symbol(lib, name);
    if (!f) {
        fprintf(stderr, "run_host: the library does not export %s\n", name);
        exit(1);
    }
    return f;
}

/* A comma-separated list of value references into vrs; returns their number. */
static size_t parse_vrs(const char *text, fmi2ValueReference *vrs) {
    size_t n = 0;
    const char *s = text;
    while (*s) {
        char *end;
        unsigned long v = strtoul(s, &end, 10);
        if (end == s || n == MAX_VARS) fail("bad value reference list");
        vrs[n++] = (fmi2ValueReference)v;
        s = *end == ',' ? end + 1 : end;
        if (*end && *end != ',') fail("bad value reference list");
    }
    return n;
}

/* Sets every input, and its derivatives up to the given order, at time t. */
static void set_inputs(fmi2Component c, set_real_t set_real, set_derivatives_t set_derivatives, int order,
                       const Input *inputs, size_t n, double t) {
    for (size_t i = 0; i < n; i++) {
        const Input *u = &inputs[i];
        double s = sin(u->w * t + u->p), co = cos(u->w * t + u->p);
        double value = u->a + u->c * t + u->b * s;
        check(set_real(c, &u->vr, 1, &value), "fmi2SetReal (input)");
        if (order > 0) {
            int orders[2] = {1, 2};
            fmi2ValueReference vr2[2] = {u->vr, u->vr};
            double d[2] = {u->c + u->b * u->w * co, -u->b * u->w * u->w * s};
            check(set_derivatives(c, vr2, (size_t)order, orders, d), "fmi2SetRealInputDerivatives");
        }
    }
}

int main(int argc, char **argv) {
    fmi2ValueReference real_vr[MAX_VARS], int_vr[MAX_VARS], param_vr[MAX_VARS], int_param_vr[MAX_VARS];
    double param_value[MAX_VARS];
    int int_param_value[MAX_VARS];
    Input inputs[MAX_VARS];
    size_t n_real = 0, n_int = 0, n_param = 0, n_int_param = 0, n_inputs = 0;
    int order = 0;
    if (argc < 5) fail("usage: run_host LIBRARY GUID T_END H [options]");
    const char *library = argv[1];
    const char *guid = argv[2];
    double t_end = strtod(argv[3], NULL);
    double h = strtod(argv[4], NULL);
    for (int i = 5; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!v) fail("an option without its value");
        i++;
        if (!strcmp(a, "--derivatives")) {
            order = atoi(v);
            if (order < 1 || order > 2) fail("--derivatives takes 1 or 2");
        } else if (!strcmp(a, "--get-real")) {
            n_real = parse_vrs(v, real_vr);
        } else if (!strcmp(a, "--get-int")) {
            n_int = parse_vrs(v, int_vr);
        } else if (!strcmp(a, "--real")) {
            unsigned vr = 0;
            if (n_param == MAX_VARS || sscanf(v, "%u=%lf", &vr, &param_value[n_param]) != 2) fail("bad --real");
            param_vr[n_param++] = vr;
        } else if (!strcmp(a, "--int")) {
            unsigned vr = 0;
            if (n_int_param == MAX_VARS || sscanf(v, "%u=%d", &vr, &int_param_value[n_int_param]) != 2)
                fail("bad --int");
            int_param_vr[n_int_param++] = vr;
        } else if (!strcmp(a, "--input")) {
            Input *u = &inputs[n_inputs];
            if (n_inputs == MAX_VARS || sscanf(v, "%u=%lf,%lf,%lf,%lf,%lf", &u->vr, &u->a, &u->c, &u->b, &u->w, &u->p) != 6)
                fail("bad --input");
            n_inputs++;
        } else {
            fail("unknown option");
        }
    }

    void *lib = open_library(library);
    if (!lib) fail("cannot load the library");
    instantiate_t instantiate = (instantiate_t)need(lib, "fmi2Instantiate");
    free_instance_t free_instance = (free_instance_t)need(lib, "fmi2FreeInstance");
    setup_t setup = (setup_t)need(lib, "fmi2SetupExperiment");
    comp_t enter_init = (comp_t)need(lib, "fmi2EnterInitializationMode");
    comp_t exit_init = (comp_t)need(lib, "fmi2ExitInitializationMode");
    comp_t terminate = (comp_t)need(lib, "fmi2Terminate");
    set_real_t set_real = (set_real_t)need(lib, "fmi2SetReal");
    get_real_t get_real = (get_real_t)need(lib, "fmi2GetReal");
    get_int_t get_int = (get_int_t)need(lib, "fmi2GetInteger");
    set_int_t set_int = (set_int_t)need(lib, "fmi2SetInteger");
    set_derivatives_t set_derivatives = (set_derivatives_t)need(lib, "fmi2SetRealInputDerivatives");
    do_step_t do_step = (do_step_t)need(lib, "fmi2DoStep");

    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component c = instantiate("run", 1 /* fmi2CoSimulation */, guid, NULL, &cb, 0, 0);
    if (!c) fail("fmi2Instantiate returned NULL");
    if (n_param) check(set_real(c, param_vr, n_param, param_value), "fmi2SetReal (parameters)");
    if (n_int_param) check(set_int(c, int_param_vr, n_int_param, int_param_value), "fmi2SetInteger (parameters)");
    check(setup(c, 0, 0.0, 0.0, 1, t_end), "fmi2SetupExperiment");
    check(enter_init(c), "fmi2EnterInitializationMode");

    double real_out[MAX_VARS];
    int int_out[MAX_VARS];
    long steps = lround(t_end / h);
    for (long k = 0; k <= steps; k++) {
        /* Time as a whole number of steps, so that no rounding accumulates. */
        double t = (double)k * h;
        if (k > 0) check(do_step(c, (double)(k - 1) * h, h, 1), "fmi2DoStep");
        set_inputs(c, set_real, set_derivatives, order, inputs, n_inputs, t);
        if (k == 0) check(exit_init(c), "fmi2ExitInitializationMode");
        if (n_real) check(get_real(c, real_vr, n_real, real_out), "fmi2GetReal");
        if (n_int) check(get_int(c, int_vr, n_int, int_out), "fmi2GetInteger");
        printf("%.17g", t);
        for (size_t i = 0; i < n_real; i++) printf(" %.17g", real_out[i]);
        for (size_t i = 0; i < n_int; i++) printf(" %d", int_out[i]);
        printf("\n");
    }
    check(terminate(c), "fmi2Terminate");
    free_instance(c);
    return 0;
}
