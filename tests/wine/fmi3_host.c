/* A minimal FMI 3.0 Co-Simulation host, the same source for Linux (dlopen) and Windows
   (LoadLibrary; cross-compiled with MinGW-w64 and run under Wine): tests/python/test_fmi3_platforms.py
   runs the FMI 3.0 twins' closed loop through it on x86_64-linux and x86_64-windows and compares.

     fmi3_host PLANT_LIB PLANT_TOKEN CTRL_LIB CTRL_TOKEN STEPS H PAYLOAD LAW
               P_OUT P_IN C_IN C_OUT PAYLOAD_VR LAW_VR

   H and PAYLOAD are the hex of the doubles' bits; P_OUT ... C_OUT comma-separated value
   references of Float64 arrays of 3 (P_OUT's first elements are the controller's inputs). Gauss-
   Seidel, controller first, t_k = k h: each line of stdout is step k's plant outputs then the
   controller's outputs, each as the 16 hex digits of its bits. Any status but fmi3OK: exit 2. */
#include <inttypes.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
typedef HMODULE Lib;
static Lib open_lib(const char *path) { return LoadLibraryA(path); }
static void *sym(Lib l, const char *name) { return (void *)GetProcAddress(l, name); }
#else
#include <dlfcn.h>
typedef void *Lib;
static Lib open_lib(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *sym(Lib l, const char *name) { return dlsym(l, name); }
#endif

typedef void *Inst;
typedef int Status;
typedef void (*Logger)(void *, Status, const char *, const char *);
typedef Inst (*InstantiateCS)(const char *, const char *, const char *, bool, bool, bool, bool,
                              const uint32_t *, size_t, void *, Logger, void *);
typedef Status (*EnterInit)(Inst, bool, double, double, bool, double);
typedef Status (*Inst1)(Inst);
typedef Status (*SetF64)(Inst, const uint32_t *, size_t, const double *, size_t);
typedef Status (*GetF64)(Inst, const uint32_t *, size_t, double *, size_t);
typedef Status (*SetI32)(Inst, const uint32_t *, size_t, const int32_t *, size_t);
typedef Status (*DoStep)(Inst, double, double, bool, bool *, bool *, bool *, double *);
typedef void (*Free)(Inst);

struct Fmu {
    Inst inst;
    EnterInit enter_init;
    Inst1 exit_init, terminate;
    SetF64 set;
    GetF64 get;
    SetI32 set_i32;
    DoStep step;
    Free free_instance;
};

static void log_message(void *env, Status status, const char *category, const char *message) {
    (void)env;
    fprintf(stderr, "[%d %s] %s\n", status, category, message);
}

static void check(Status s, const char *what) {
    if (s != 0) {
        fprintf(stderr, "%s returned %d\n", what, s);
        exit(2);
    }
}

static void *need(Lib l, const char *name) {
    void *p = sym(l, name);
    if (!p) {
        fprintf(stderr, "missing %s\n", name);
        exit(2);
    }
    return p;
}

static struct Fmu load(const char *path, const char *token, const char *name) {
    Lib l = open_lib(path);
    if (!l) {
        fprintf(stderr, "cannot load %s\n", path);
        exit(2);
    }
    struct Fmu f;
    InstantiateCS instantiate = (InstantiateCS)need(l, "fmi3InstantiateCoSimulation");
    f.enter_init = (EnterInit)need(l, "fmi3EnterInitializationMode");
    f.exit_init = (Inst1)need(l, "fmi3ExitInitializationMode");
    f.terminate = (Inst1)need(l, "fmi3Terminate");
    f.set = (SetF64)need(l, "fmi3SetFloat64");
    f.get = (GetF64)need(l, "fmi3GetFloat64");
    f.set_i32 = (SetI32)need(l, "fmi3SetInt32");
    f.step = (DoStep)need(l, "fmi3DoStep");
    f.free_instance = (Free)need(l, "fmi3FreeInstance");
    f.inst = instantiate(name, token, "", false, false, false, false, NULL, 0, NULL, log_message, NULL);
    if (!f.inst) {
        fprintf(stderr, "%s: instantiation refused\n", name);
        exit(2);
    }
    return f;
}

static double from_hex(const char *s) {
    uint64_t bits = strtoull(s, NULL, 16);
    double x;
    memcpy(&x, &bits, sizeof x);
    return x;
}

static size_t vrs(const char *list, uint32_t *out) {
    size_t n = 0;
    const char *p = list;
    while (*p) {
        out[n++] = (uint32_t)strtoul(p, (char **)&p, 10);
        if (*p == ',') p++;
    }
    return n;
}

static void print_hex(const double *v, size_t n) {
    for (size_t i = 0; i < n; i++) {
        uint64_t bits;
        memcpy(&bits, &v[i], sizeof bits);
        printf("%016" PRIx64 " ", bits);
    }
}

int main(int argc, char **argv) {
    if (argc != 15) {
        fprintf(stderr, "usage: see the comment at the top of fmi3_host.c\n");
        return 1;
    }
    struct Fmu plant = load(argv[1], argv[2], "plant");
    struct Fmu ctrl = load(argv[3], argv[4], "controller");
    long steps = strtol(argv[5], NULL, 10);
    double h = from_hex(argv[6]), payload = from_hex(argv[7]);
    int32_t law = (int32_t)strtol(argv[8], NULL, 10);
    uint32_t p_out[16], p_in[4], c_in[4], c_out[8], payload_vr, law_vr;
    size_t np_out = vrs(argv[9], p_out), np_in = vrs(argv[10], p_in);
    size_t nc_in = vrs(argv[11], c_in), nc_out = vrs(argv[12], c_out);
    payload_vr = (uint32_t)strtoul(argv[13], NULL, 10);
    law_vr = (uint32_t)strtoul(argv[14], NULL, 10);
    double po[48], co[24];
    bool ev, term, early;
    double last;

    check(plant.set(plant.inst, &payload_vr, 1, &payload, 1), "plant payload");
    check(ctrl.set_i32(ctrl.inst, &law_vr, 1, &law, 1), "controller law");
    check(plant.enter_init(plant.inst, false, 0.0, 0.0, false, 0.0), "plant enterInitializationMode");
    check(plant.exit_init(plant.inst), "plant exitInitializationMode");
    check(ctrl.enter_init(ctrl.inst, false, 0.0, 0.0, false, 0.0), "controller enterInitializationMode");
    check(ctrl.exit_init(ctrl.inst), "controller exitInitializationMode");
    for (long k = 0; k < steps; k++) {
        double t = (double)k * h;
        check(plant.get(plant.inst, p_out, np_out, po, 3 * np_out), "plant get");
        check(ctrl.set(ctrl.inst, c_in, nc_in, po, 3 * nc_in), "controller set");
        check(ctrl.step(ctrl.inst, t, h, true, &ev, &term, &early, &last), "controller doStep");
        check(ctrl.get(ctrl.inst, c_out, nc_out, co, 3 * nc_out), "controller get");
        check(plant.set(plant.inst, p_in, np_in, co, 3 * np_in), "plant set");
        check(plant.step(plant.inst, t, h, true, &ev, &term, &early, &last), "plant doStep");
        print_hex(po, 3 * np_out);
        print_hex(co, 3 * nc_out);
        printf("\n");
    }
    check(plant.terminate(plant.inst), "plant terminate");
    check(ctrl.terminate(ctrl.inst), "controller terminate");
    plant.free_instance(plant.inst);
    ctrl.free_instance(ctrl.inst);
    return 0;
}
