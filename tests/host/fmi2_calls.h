/* The FMI 2.0 types and the signatures of the calls the C hosts of the tests make (host.c,
 * run_host.c), as fmi2TypesPlatform.h and fmi2FunctionTypes.h of the standard define them. */
#ifndef FMI2_CALLS_H
#define FMI2_CALLS_H

#include <stddef.h>

typedef void *fmi2Component;
typedef int fmi2Status;
typedef unsigned int fmi2ValueReference;
typedef struct {
    void (*logger)(void *, const char *, fmi2Status, const char *, const char *, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, fmi2Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;

typedef fmi2Component (*instantiate_t)(const char *, int, const char *, const char *, const fmi2CallbackFunctions *,
                                       int, int);
typedef void (*free_instance_t)(fmi2Component);
typedef fmi2Status (*setup_t)(fmi2Component, int, double, double, int, double);
typedef fmi2Status (*comp_t)(fmi2Component);
typedef fmi2Status (*set_real_t)(fmi2Component, const fmi2ValueReference *, size_t, const double *);
typedef fmi2Status (*get_real_t)(fmi2Component, const fmi2ValueReference *, size_t, double *);
typedef fmi2Status (*set_int_t)(fmi2Component, const fmi2ValueReference *, size_t, const int *);
typedef fmi2Status (*get_int_t)(fmi2Component, const fmi2ValueReference *, size_t, int *);
typedef fmi2Status (*set_derivatives_t)(fmi2Component, const fmi2ValueReference *, size_t, const int *,
                                        const double *);
typedef fmi2Status (*do_step_t)(fmi2Component, double, double, int);
typedef fmi2Status (*get_state_t)(fmi2Component, void **);
typedef fmi2Status (*set_state_t)(fmi2Component, void *);
typedef fmi2Status (*free_state_t)(fmi2Component, void **);
typedef fmi2Status (*ser_size_t)(fmi2Component, void *, size_t *);
typedef fmi2Status (*ser_t)(fmi2Component, void *, char *, size_t);
typedef fmi2Status (*deser_t)(fmi2Component, const char *, size_t, void **);
typedef fmi2Status (*debug_t)(fmi2Component, int, size_t, const char *const *);

#endif
