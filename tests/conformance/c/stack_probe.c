/* Peak stack use of an FMU's calls (issue 12, item 13).
 *
 * Runs one whole life of an instance -- instantiate, setup, initialization, exitInitializationMode,
 * 200 doSteps with inputs set and outputs read, FMU state get / serialize / deserialize / set,
 * terminate, reset, free -- on a thread whose stack this program allocates and paints, then
 * reports how deep the calls reached (the lowest byte no longer holding the paint). Also runs the
 * same life on a thread of exactly --stack bytes, which must complete.
 *
 *   stack_probe LIB.so GUID STACK_BYTES NIN IN_VR... NOUT OUT_VR...
 *
 * Prints "peak_stack_bytes N" and "small_stack_ok BYTES" and exits 0, or says what failed.
 */
#include <dlfcn.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *C;
typedef int St;
typedef void (*Logger)(void *, const char *, int, const char *, const char *, ...);
typedef struct {
    Logger logger;
    void *(*allocate)(size_t, size_t);
    void (*free_memory)(void *);
    void (*step_finished)(void *, int);
    void *env;
} Callbacks;

static void logger(void *env, const char *name, int status, const char *cat, const char *msg, ...) {
    (void)env; (void)name; (void)status; (void)cat; (void)msg;
}

static void *lib;
static const char *guid;
static unsigned in_vr[64], out_vr[64];
static size_t n_in, n_out;
static int failed;

#define FN(name, ret, args) ret(*name) args = (ret(*) args)dlsym(lib, #name)
#define MUST(call) do { St s_ = (call); if (s_ > 1) { fprintf(stderr, "%s returned %d\n", #call, s_); failed = 1; return NULL; } } while (0)

static void *life(void *arg) {
    (void)arg;
    FN(fmi2Instantiate, C, (const char *, int, const char *, const char *, const Callbacks *, int, int));
    FN(fmi2SetupExperiment, St, (C, int, double, double, int, double));
    FN(fmi2EnterInitializationMode, St, (C));
    FN(fmi2ExitInitializationMode, St, (C));
    FN(fmi2GetReal, St, (C, const unsigned *, size_t, double *));
    FN(fmi2SetReal, St, (C, const unsigned *, size_t, const double *));
    FN(fmi2DoStep, St, (C, double, double, int));
    FN(fmi2GetFMUstate, St, (C, void **));
    FN(fmi2SetFMUstate, St, (C, void *));
    FN(fmi2FreeFMUstate, St, (C, void **));
    FN(fmi2SerializedFMUstateSize, St, (C, void *, size_t *));
    FN(fmi2SerializeFMUstate, St, (C, void *, char *, size_t));
    FN(fmi2DeSerializeFMUstate, St, (C, const char *, size_t, void **));
    FN(fmi2Terminate, St, (C));
    FN(fmi2Reset, St, (C));
    FN(fmi2FreeInstance, void, (C));
    Callbacks cb = {logger, calloc, free, NULL, NULL};
    C c = fmi2Instantiate("probe", 1, guid, "file:///tmp", &cb, 0, 1);
    if (!c) { fprintf(stderr, "fmi2Instantiate failed\n"); failed = 1; return NULL; }
    double in[64] = {0}, out[64];
    MUST(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0));
    MUST(fmi2EnterInitializationMode(c));
    MUST(fmi2GetReal(c, out_vr, n_out, out)); /* the initialization-mode preview */
    MUST(fmi2ExitInitializationMode(c));
    double t = 0.0, h = 1e-3;
    for (int k = 0; k < 200; k++, t += h) {
        for (size_t i = 0; i < n_in; i++) in[i] = (k / 50) % 2 ? 1.0 : -1.0;
        MUST(fmi2SetReal(c, in_vr, n_in, in));
        MUST(fmi2DoStep(c, t, h, 1));
        MUST(fmi2GetReal(c, out_vr, n_out, out));
    }
    void *s = NULL, *s2 = NULL;
    size_t size = 0;
    MUST(fmi2GetFMUstate(c, &s));
    MUST(fmi2SerializedFMUstateSize(c, s, &size));
    char *bytes = malloc(size);
    MUST(fmi2SerializeFMUstate(c, s, bytes, size));
    MUST(fmi2DeSerializeFMUstate(c, bytes, size, &s2));
    MUST(fmi2SetFMUstate(c, s2));
    MUST(fmi2DoStep(c, t, h, 1));
    MUST(fmi2FreeFMUstate(c, &s));
    MUST(fmi2FreeFMUstate(c, &s2));
    free(bytes);
    MUST(fmi2Terminate(c));
    MUST(fmi2Reset(c));
    fmi2FreeInstance(c);
    return NULL;
}

#define PAINT 0xA5
#define PROBE_STACK (4u << 20)

int main(int argc, char **argv) {
    if (argc < 5) { fprintf(stderr, "usage: see the header\n"); return 2; }
    lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "dlopen: %s\n", dlerror()); return 2; }
    guid = argv[2];
    size_t small = strtoul(argv[3], NULL, 10);
    int a = 4;
    n_in = strtoul(argv[a++], NULL, 10);
    for (size_t i = 0; i < n_in; i++) in_vr[i] = strtoul(argv[a++], NULL, 10);
    n_out = strtoul(argv[a++], NULL, 10);
    for (size_t i = 0; i < n_out; i++) out_vr[i] = strtoul(argv[a++], NULL, 10);

    /* 1. Painted stack: how deep did the calls go? (Stacks grow down on x86_64.) */
    unsigned char *stack = aligned_alloc(4096, PROBE_STACK);
    memset(stack, PAINT, PROBE_STACK);
    pthread_attr_t attr;
    pthread_attr_init(&attr);
    pthread_attr_setstack(&attr, stack, PROBE_STACK);
    pthread_t th;
    if (pthread_create(&th, &attr, life, NULL)) { fprintf(stderr, "pthread_create failed\n"); return 2; }
    pthread_join(th, NULL);
    if (failed) return 1;
    size_t lowest = 0;
    while (lowest < PROBE_STACK && stack[lowest] == PAINT) lowest++;
    printf("peak_stack_bytes %zu\n", (size_t)PROBE_STACK - lowest);

    /* 2. The same life on a thread of exactly `small` bytes. */
    pthread_attr_t small_attr;
    pthread_attr_init(&small_attr);
    if (pthread_attr_setstacksize(&small_attr, small)) { fprintf(stderr, "stack size %zu refused\n", small); return 2; }
    if (pthread_create(&th, &small_attr, life, NULL)) { fprintf(stderr, "pthread_create failed\n"); return 2; }
    pthread_join(th, NULL);
    if (failed) return 1;
    printf("small_stack_ok %zu\n", small);
    free(stack);
    return 0;
}
