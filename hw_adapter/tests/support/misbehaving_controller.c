/* A controller FMU (FMI 2.0 Co-Simulation) with the controller's interface
 * (the 20 inputs x_r..q4_c, outputs u1..u4 and q1_d..q4_d, parameter t_s)
 * that commands 2.0 V on every drive and q_d = q_c, and misbehaves at its
 * `at_step`-th doStep as its Integer parameter `mode` says:
 *   0 never, 1 segfault, 2 abort, 3 exit(0), 4 spin forever in doStep,
 *   5 sleep `sleep_ms` ms in doStep (then answer), 6 return fmi2Error,
 *   7 output NaN volts;
 * and, when its tunable Real parameter `Kp4` (value reference VR_KP4, the
 * controller's, given by the test) is set after initialization:
 *   8 segfault, 9 spin forever in fmi2SetReal.
 * The tests build it with cc and host it in the adapter, to show that the
 * drives stay safe whatever a user's controller FMU does.
 */
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef void *fmi2Component;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef const char *fmi2String;
typedef int fmi2Status;
enum { fmi2OK = 0, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal };

#define N_IN 20
#define VR_U 20
#define VR_QD 24
#define VR_TS 28
#define VR_MODE 100
#define VR_AT 101
#define VR_SLEEP 102
#ifndef VR_KP4
#error "VR_KP4 (the controller table's value reference of Kp4) must be defined"
#endif

typedef struct {
    double in[N_IN];
    double u[4];
    double q_d[4];
    double t_s;
    double kp4;
    int initialized;
    int mode, at_step, sleep_ms;
    long steps;
} Model;

fmi2Component fmi2Instantiate(fmi2String name, int type, fmi2String guid, fmi2String loc,
                              const void *cb, fmi2Boolean visible, fmi2Boolean logging) {
    (void)name; (void)type; (void)guid; (void)loc; (void)cb; (void)visible; (void)logging;
    Model *m = calloc(1, sizeof *m);
    if (!m) return NULL;
    m->t_s = T_S_START;
    m->at_step = 300;
    m->sleep_ms = 200;
    return m;
}
void fmi2FreeInstance(fmi2Component c) { free(c); }
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean a, fmi2Real b, fmi2Real d, fmi2Boolean e, fmi2Real f) {
    (void)c; (void)a; (void)b; (void)d; (void)e; (void)f; return fmi2OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { ((Model *)c)->initialized = 1; return fmi2OK; }
fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String *cat) {
    (void)c; (void)on; (void)n; (void)cat; return fmi2OK;
}

static double *real_at(Model *m, fmi2ValueReference vr) {
    if (vr < N_IN) return &m->in[vr];
    if (vr >= VR_U && vr < VR_U + 4) return &m->u[vr - VR_U];
    if (vr >= VR_QD && vr < VR_QD + 4) return &m->q_d[vr - VR_QD];
    if (vr == VR_TS) return &m->t_s;
    if (vr == VR_KP4) return &m->kp4;
    return NULL;
}
static int *int_at(Model *m, fmi2ValueReference vr) {
    return vr == VR_MODE ? &m->mode : vr == VR_AT ? &m->at_step : vr == VR_SLEEP ? &m->sleep_ms : NULL;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference *vr, size_t n, fmi2Real *v) {
    for (size_t i = 0; i < n; ++i) { double *p = real_at(c, vr[i]); if (!p) return fmi2Error; v[i] = *p; }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference *vr, size_t n, const fmi2Real *v) {
    Model *m = c;
    for (size_t i = 0; i < n; ++i) {
        double *p = real_at(c, vr[i]);
        if (!p) return fmi2Error;
        if (vr[i] == VR_KP4 && m->initialized) {
            if (m->mode == 8) { volatile int *q = (volatile int *)16; *q = 1; }
            if (m->mode == 9) { volatile long spin = 0; for (;;) ++spin; }
        }
        *p = v[i];
    }
    return fmi2OK;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference *vr, size_t n, fmi2Integer *v) {
    for (size_t i = 0; i < n; ++i) { int *p = int_at(c, vr[i]); if (!p) return fmi2Error; v[i] = *p; }
    return fmi2OK;
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference *vr, size_t n, const fmi2Integer *v) {
    for (size_t i = 0; i < n; ++i) { int *p = int_at(c, vr[i]); if (!p) return fmi2Error; *p = v[i]; }
    return fmi2OK;
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference *vr, size_t n, fmi2Boolean *v) {
    (void)c; (void)vr; (void)v; return n == 0 ? fmi2OK : fmi2Error;
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference *vr, size_t n, const fmi2Boolean *v) {
    (void)c; (void)vr; (void)v; return n == 0 ? fmi2OK : fmi2Error;
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference *vr, size_t n, fmi2String *v) {
    (void)c; (void)vr; (void)v; return n == 0 ? fmi2OK : fmi2Error;
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference *vr, size_t n, const fmi2String *v) {
    (void)c; (void)vr; (void)v; return n == 0 ? fmi2OK : fmi2Error;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_prior) {
    Model *m = c;
    (void)t; (void)h; (void)no_prior;
    m->steps += 1;
    for (int i = 0; i < 4; ++i) {
        m->u[i] = 2.0;
        m->q_d[i] = m->in[16 + i];
    }
    if (m->steps == m->at_step) {
        switch (m->mode) {
        case 1: { volatile int *p = (volatile int *)16; *p = 1; break; }
        case 2: abort();
        case 3: exit(0);
        case 4: { volatile long spin = 0; for (;;) ++spin; }
        case 5: {
            struct timespec ts = {m->sleep_ms / 1000, (long)(m->sleep_ms % 1000) * 1000000L};
            nanosleep(&ts, NULL);
            break;
        }
        case 6: return fmi2Error;
        case 7: for (int i = 0; i < 4; ++i) m->u[i] = NAN; break;
        default: break;
        }
    }
    return fmi2OK;
}
