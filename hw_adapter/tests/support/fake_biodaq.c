/* A stand-in for Advantech's libbiodaq.so (DAQNavi 4) for the tests.
 *
 * It exports what the real library exports, AdxDaqNaviLibInitialize, which
 * returns the DaqNaviLib function table of bdaqctrl.h; the entries the
 * adapter calls sit at the header's indices with the header's signatures.
 * It emulates one PCI-1784 (4 up/down counters) and one PCI-1720 (4 analog
 * outputs) and records what the adapter did, through fake_* functions the
 * tests call. Written for these tests from the header's declarations.
 *
 * When FAKE_BIODAQ_WRITE_LOG names a file, every analog output write is
 * also appended to it as one line "<CLOCK_REALTIME ns> <pid> <channel>
 * <requested microvolts>", with write(2) on an O_APPEND descriptor (no buffering, no
 * allocation: it survives a SIGKILL of the writer, and the adapter and its
 * forked watchdog process append to the same card log).
 */
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <wchar.h>

typedef void (*DAQ_FN)(void *);
typedef struct DaqNaviLib {
    int32_t Version;
    int32_t Revision;
    DAQ_FN const *Global;
    DAQ_FN const *Base;
    DAQ_FN const *Ai;
    DAQ_FN const *Ao;
    DAQ_FN const *Dio;
    DAQ_FN const *Cntr;
} DaqNaviLib;

typedef struct DeviceInformation {
    int32_t DeviceNumber;
    int32_t DeviceMode;
    int32_t ModuleIndex;
    wchar_t Description[64];
} DeviceInformation;

enum {
    Success = 0,
    ErrorHandleNotValid = (int32_t)0xE0000000,
    ErrorParamOutOfRange = (int32_t)0xE0000001,
    ErrorDeviceNotExist = (int32_t)0xE0000015,
    ErrorFuncNotInited = (int32_t)0xE0000018,
};

enum { SceInstantAo = 1 << 3, SceInstantDi = 1 << 5, SceUdCounter = 1 << 13 };

#define NCH 4

typedef struct Ctrl {
    int kind;
    int selected;
    int ch_start, ch_count, enabled;
    struct Chan { struct Ctrl *owner; int index; } chans[NCH];
    struct Arr { struct Ctrl *owner; } arr;
} Ctrl;

static Ctrl ctrls[8];
static int n_ctrls;

/* Emulated hardware and what the adapter did to it. */
static int32_t counts[NCH];
static int32_t counting_type[NCH];
static int32_t value_range[NCH] = {-1, -1, -1, -1};
static double ao_volts[NCH];
static int64_t ao_writes;
static int64_t reads;
static uint32_t fail_read_code;
static uint32_t fail_write_code;
static int value_resets;
static uint8_t di_level = 1;

/* ---- test controls ---- */
void fake_set_count(int ch, int32_t v) { if (ch >= 0 && ch < NCH) counts[ch] = v; }
void fake_fail_read(uint32_t code) { fail_read_code = code; }
void fake_fail_write(uint32_t code) { fail_write_code = code; }
double fake_ao_volts(int ch) { return (ch >= 0 && ch < NCH) ? ao_volts[ch] : 0.0; }
int32_t fake_value_range(int ch) { return (ch >= 0 && ch < NCH) ? value_range[ch] : -2; }
int32_t fake_counting_type(int ch) { return (ch >= 0 && ch < NCH) ? counting_type[ch] : -2; }
int64_t fake_ao_writes(void) { return ao_writes; }
int64_t fake_reads(void) { return reads; }
int fake_value_resets(void) { return value_resets; }
int fake_open_objects(void) { int n = 0; for (int i = 0; i < n_ctrls; ++i) n += ctrls[i].kind != 0; return n; }
void fake_set_di(uint8_t level) { di_level = level; }
void fake_reset(void) {
    memset(ctrls, 0, sizeof ctrls); n_ctrls = 0;
    memset(counts, 0, sizeof counts); memset(counting_type, 0, sizeof counting_type);
    for (int i = 0; i < NCH; ++i) { value_range[i] = -1; ao_volts[i] = 0.0; }
    ao_writes = reads = 0; fail_read_code = fail_write_code = 0; value_resets = 0; di_level = 1;
}

/* ---- Base ---- */
static int32_t array_get_length(void *arr) { (void)arr; return NCH; }
static void *array_get_item(void *arr, int32_t i) {
    Ctrl *c = ((struct Arr *)arr)->owner;
    return (i >= 0 && i < NCH) ? (void *)&c->chans[i] : NULL;
}
static void dispose(void *obj) { Ctrl *c = obj; if (c) c->kind = 0; }
static uint32_t set_selected_device(void *obj, DeviceInformation const *info) {
    Ctrl *c = obj;
    const wchar_t *want = c->kind == SceUdCounter ? L"PCI-1784,BID#0"
                        : c->kind == SceInstantAo ? L"PCI-1720,BID#0"
                        : L"PCI-1784,BID#0";
    if (wcscmp(info->Description, want) != 0) return (uint32_t)ErrorDeviceNotExist;
    c->selected = 1;
    return Success;
}
static void *create(int32_t scenario) {
    if (n_ctrls >= 8) return NULL;
    Ctrl *c = &ctrls[n_ctrls++];
    memset(c, 0, sizeof *c);
    c->kind = scenario;
    c->arr.owner = c;
    for (int i = 0; i < NCH; ++i) { c->chans[i].owner = c; c->chans[i].index = i; }
    return c;
}

static int write_log_fd = -2;

/* Appends one line per written channel (async-signal-safe calls only). */
static void log_write(int ch, double v) {
    if (write_log_fd == -2) {
        const char *p = getenv("FAKE_BIODAQ_WRITE_LOG");
        write_log_fd = p ? open(p, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644) : -1;
    }
    if (write_log_fd < 0) return;
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    char line[96];
    long mv = (long)(v * 1e6 + (v < 0 ? -0.5 : 0.5)); /* microvolts, integer formatting only */
    int n = snprintf(line, sizeof line, "%lld %d %d %ld\n",
                     (long long)ts.tv_sec * 1000000000LL + ts.tv_nsec, (int)getpid(), ch, mv);
    if (n > 0) (void)!write(write_log_fd, line, (size_t)n);
}

/* ---- Ao ---- */
static void *ao_get_channels(void *obj) { return &((Ctrl *)obj)->arr; }
static uint32_t ao_channel_set_value_range(void *ch, int32_t vr) {
    struct Chan *c = ch;
    if (!c->owner->selected) return (uint32_t)ErrorFuncNotInited;
    value_range[c->index] = vr;
    return Success;
}
static uint32_t ao_write_any(void *obj, int32_t start, int32_t count, void *raw, double *scaled) {
    Ctrl *c = obj; (void)raw;
    if (!c->selected) return (uint32_t)ErrorFuncNotInited;
    if (fail_write_code) return fail_write_code;
    if (start < 0 || count < 1 || start + count > NCH || !scaled) return (uint32_t)ErrorParamOutOfRange;
    for (int i = 0; i < count; ++i) {
        if (value_range[start + i] != 1) return (uint32_t)ErrorFuncNotInited; /* range never set */
        double v = scaled[i];
        if (v > 10.0) v = 10.0;
        if (v < -10.0) v = -10.0;
        /* 12-bit over +-10 V, as the PCI-1720 */
        long code = (long)((v + 10.0) / 20.0 * 4095.0 + 0.5);
        ao_volts[start + i] = code * 20.0 / 4095.0 - 10.0;
        log_write(start + i, scaled[i]);
    }
    ++ao_writes;
    return Success;
}

/* ---- Cntr ---- */
static uint32_t ud_set_channel_start(void *obj, int32_t v) { ((Ctrl *)obj)->ch_start = v; return Success; }
static uint32_t ud_set_channel_count(void *obj, int32_t v) { ((Ctrl *)obj)->ch_count = v; return Success; }
static uint32_t ud_set_enabled(void *obj, int8_t v) { ((Ctrl *)obj)->enabled = v; return Success; }
static void *ud_get_channels(void *obj) { return &((Ctrl *)obj)->arr; }
static uint32_t ud_channel_set_counting_type(void *ch, int32_t t) {
    struct Chan *c = ch;
    counting_type[c->index] = t;
    return Success;
}
static uint32_t ud_value_reset(void *obj) { (void)obj; memset(counts, 0, sizeof counts); ++value_resets; return Success; }
static uint32_t ud_read(void *obj, int32_t count, int32_t *buf) {
    Ctrl *c = obj;
    if (!c->selected || !c->enabled) return (uint32_t)ErrorFuncNotInited;
    if (fail_read_code) return fail_read_code;
    if (count != c->ch_count) return (uint32_t)ErrorParamOutOfRange;
    for (int i = 0; i < count; ++i) buf[i] = counts[c->ch_start + i];
    ++reads;
    return Success;
}

/* ---- Dio ---- */
static uint32_t di_read_bit(void *obj, int32_t port, int32_t bit, uint8_t *data) {
    (void)obj; (void)port; (void)bit;
    *data = di_level;
    return Success;
}

static DAQ_FN global_tbl[16];
static DAQ_FN base_tbl[128];
static DAQ_FN ai_tbl[8];
static DAQ_FN ao_tbl[64];
static DAQ_FN dio_tbl[64];
static DAQ_FN cntr_tbl[192];
static DaqNaviLib lib;

DaqNaviLib const *AdxDaqNaviLibInitialize(void) {
    base_tbl[1] = (DAQ_FN)array_get_length;
    base_tbl[2] = (DAQ_FN)array_get_item;
    base_tbl[84] = (DAQ_FN)dispose;
    base_tbl[86] = (DAQ_FN)set_selected_device;
    base_tbl[91] = (DAQ_FN)create;
    ao_tbl[2] = (DAQ_FN)ao_channel_set_value_range;
    ao_tbl[26] = (DAQ_FN)ao_get_channels;
    ao_tbl[32] = (DAQ_FN)ao_write_any;
    dio_tbl[49] = (DAQ_FN)di_read_bit;
    cntr_tbl[36] = (DAQ_FN)ud_set_channel_start;
    cntr_tbl[38] = (DAQ_FN)ud_set_channel_count;
    cntr_tbl[40] = (DAQ_FN)ud_set_enabled;
    cntr_tbl[116] = (DAQ_FN)ud_channel_set_counting_type;
    cntr_tbl[126] = (DAQ_FN)ud_value_reset;
    cntr_tbl[127] = (DAQ_FN)ud_read;
    cntr_tbl[128] = (DAQ_FN)ud_get_channels;
    lib.Version = 0x400;
    lib.Revision = 1;
    lib.Global = global_tbl;
    lib.Base = base_tbl;
    lib.Ai = ai_tbl;
    lib.Ao = ao_tbl;
    lib.Dio = dio_tbl;
    lib.Cntr = cntr_tbl;
    return &lib;
}
