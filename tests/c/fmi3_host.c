/* A minimal FMI 3.0 co-simulation master in C, the twin of fmi2_host.c: dlopens
 * binaries/x86_64-linux/TankerSlosh.so from an unzipped TankerSlosh3.fmu (argv[1]), runs two
 * instances at once (instantiate -> init -> doStep loop -> terminate -> free), checks that a bad
 * value is refused and the state kept, and FMU state save/restore and serialization bit-for-bit.
 * The FMI 3.0 types are written out here as fmi3PlatformTypes.h declares them. */
#include <dlfcn.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *fmi3Instance;
typedef void *fmi3InstanceEnvironment;
typedef void *fmi3FMUState;
typedef uint32_t fmi3ValueReference;
typedef double fmi3Float64;
typedef int64_t fmi3Int64;
typedef bool fmi3Boolean;
typedef char fmi3Char;
typedef const fmi3Char *fmi3String;
typedef uint8_t fmi3Byte;
typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
typedef void (*fmi3LogMessageCallback)(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String);
typedef void (*fmi3IntermediateUpdateCallback)(fmi3InstanceEnvironment, fmi3Float64, fmi3Boolean, fmi3Boolean,
                                               fmi3Boolean, fmi3Boolean, fmi3Boolean *, fmi3Float64 *);

typedef fmi3Instance (*InstantiateCS)(fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean, fmi3Boolean,
                                      fmi3Boolean, const fmi3ValueReference *, size_t, fmi3InstanceEnvironment,
                                      fmi3LogMessageCallback, fmi3IntermediateUpdateCallback);
typedef void (*FreeInstance)(fmi3Instance);
typedef fmi3Status (*EnterInit)(fmi3Instance, fmi3Boolean, fmi3Float64, fmi3Float64, fmi3Boolean, fmi3Float64);
typedef fmi3Status (*Simple)(fmi3Instance);
typedef fmi3Status (*GetFloat64)(fmi3Instance, const fmi3ValueReference *, size_t, fmi3Float64 *, size_t);
typedef fmi3Status (*SetFloat64)(fmi3Instance, const fmi3ValueReference *, size_t, const fmi3Float64 *, size_t);
typedef fmi3Status (*SetInt64)(fmi3Instance, const fmi3ValueReference *, size_t, const fmi3Int64 *, size_t);
typedef fmi3Status (*DoStep)(fmi3Instance, fmi3Float64, fmi3Float64, fmi3Boolean, fmi3Boolean *, fmi3Boolean *,
                             fmi3Boolean *, fmi3Float64 *);
typedef fmi3Status (*GetState)(fmi3Instance, fmi3FMUState *);
typedef fmi3Status (*SetState)(fmi3Instance, fmi3FMUState);
typedef fmi3Status (*FreeState)(fmi3Instance, fmi3FMUState *);
typedef fmi3Status (*SerializedSize)(fmi3Instance, fmi3FMUState, size_t *);
typedef fmi3Status (*Serialize)(fmi3Instance, fmi3FMUState, fmi3Byte *, size_t);
typedef fmi3Status (*Deserialize)(fmi3Instance, const fmi3Byte *, size_t, fmi3FMUState *);
typedef const char *(*GetVersion)(void);

static struct {
    GetVersion getVersion;
    InstantiateCS instantiate;
    FreeInstance freeInstance;
    EnterInit enterInit;
    Simple exitInit, terminate, reset;
    GetFloat64 getFloat64;
    SetFloat64 setFloat64;
    SetInt64 setInt64;
    DoStep doStep;
    GetState getState;
    SetState setState;
    FreeState freeState;
    SerializedSize serializedSize;
    Serialize serialize;
    Deserialize deserialize;
} F;

#include "check.h"

/* The last error message, for the checks on its text. */
static char last_error[1024];

static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    (void)env;
    if (status == fmi3Error) snprintf(last_error, sizeof last_error, "%s", message);
    if (status == fmi3OK) return;
    fprintf(stderr, "[%d %s] %s\n", (int)status, category, message);
}

#include "fmu_host.h"

static fmi3Instance instantiate(const char *name, const char *token, const char *resources) {
    return F.instantiate(name, token, resources, false, false, false, false, NULL, 0, NULL, logger, NULL);
}

/* One step; checks the FMI 3.0 output arguments of a step that ran to completion. */
static fmi3Status step(fmi3Instance c, fmi3Float64 t, fmi3Float64 h) {
    fmi3Boolean event = true, terminate = true, early = true;
    fmi3Float64 last = -1.0;
    fmi3Status s = F.doStep(c, t, h, true, &event, &terminate, &early, &last);
    if (s == fmi3OK) CHECK(!event && !terminate && !early && last == t + h, "doStep outputs at %g", t);
    return s;
}

int main(int argc, char **argv) {
    char path[4096], token[128], resources[4200];
    char *xml;
    void *lib;
    fmi3Instance a, b;
    fmi3ValueReference vr_steer, vr_fill, vr_roll, vr_ratio, vr_mode;
    fmi3Float64 t = 0.0, h = 0.01, fill_a = 0.6, fill_b = 0.3, ratio = 20.0, ra = 0, rb = 0, bad = 1.5, kept = 0;
    fmi3Int64 mode = 7;
    fmi3FMUState saved = NULL, restored = NULL;
    fmi3Float64 after_save[100], after_restore[100];
    size_t size = 0;
    fmi3Byte *blob;
    int k;

    if (argc < 2) {
        fprintf(stderr, "usage: %s UNZIPPED_FMU_DIR\n", argv[0]);
        return 2;
    }
    snprintf(path, sizeof path, "%s/modelDescription.xml", argv[1]);
    xml = read_file(path);
    if (!xml || !attribute_after(xml, "<fmiModelDescription", "instantiationToken", token, sizeof token)) {
        fprintf(stderr, "cannot read the instantiationToken from %s\n", path);
        return 2;
    }
    vr_steer = vr_of(xml, "steer");
    vr_fill = vr_of(xml, "fill");
    vr_roll = vr_of(xml, "roll_angle");
    vr_ratio = vr_of(xml, "steering_ratio");
    vr_mode = vr_of(xml, "mode");
    free(xml);

    snprintf(path, sizeof path, "%s/binaries/x86_64-linux/TankerSlosh.so", argv[1]);
    lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 2;
    }
    *(void **)&F.getVersion = sym(lib, "fmi3GetVersion");
    *(void **)&F.instantiate = sym(lib, "fmi3InstantiateCoSimulation");
    *(void **)&F.freeInstance = sym(lib, "fmi3FreeInstance");
    *(void **)&F.enterInit = sym(lib, "fmi3EnterInitializationMode");
    *(void **)&F.exitInit = sym(lib, "fmi3ExitInitializationMode");
    *(void **)&F.terminate = sym(lib, "fmi3Terminate");
    *(void **)&F.reset = sym(lib, "fmi3Reset");
    *(void **)&F.getFloat64 = sym(lib, "fmi3GetFloat64");
    *(void **)&F.setFloat64 = sym(lib, "fmi3SetFloat64");
    *(void **)&F.setInt64 = sym(lib, "fmi3SetInt64");
    *(void **)&F.doStep = sym(lib, "fmi3DoStep");
    *(void **)&F.getState = sym(lib, "fmi3GetFMUState");
    *(void **)&F.setState = sym(lib, "fmi3SetFMUState");
    *(void **)&F.freeState = sym(lib, "fmi3FreeFMUState");
    *(void **)&F.serializedSize = sym(lib, "fmi3SerializedFMUStateSize");
    *(void **)&F.serialize = sym(lib, "fmi3SerializeFMUState");
    *(void **)&F.deserialize = sym(lib, "fmi3DeserializeFMUState");
    CHECK(strcmp(F.getVersion(), "3.0") == 0, "fmi3GetVersion");

    /* resourcePath is a path (FMI 3.0), and may be NULL. */
    snprintf(resources, sizeof resources, "%s/resources/", argv[1]);
    CHECK(instantiate("x", "{wrong-token}", resources) == NULL, "a wrong instantiation token is refused");
    a = instantiate("a", token, resources);
    b = instantiate("b", token, NULL);
    CHECK(a && b, "instantiate");
    if (!a || !b) return 1;
    CHECK(F.setFloat64(a, &vr_fill, 1, &fill_a, 1) == fmi3OK, "fill a");
    /* Volume 0.3 is height 0.34, outside the fitted box of eq (39): a warning. */
    CHECK(F.setFloat64(b, &vr_fill, 1, &fill_b, 1) == fmi3Warning, "fill b warns");
    CHECK(F.setFloat64(a, &vr_ratio, 1, &ratio, 1) == fmi3OK && F.setFloat64(b, &vr_ratio, 1, &ratio, 1) == fmi3OK,
          "ratio");
    /* An enumeration value outside the items: refused, naming the variable, the value and the items. */
    CHECK(F.setInt64(a, &vr_mode, 1, &mode, 1) == fmi3Error, "mode 7 is refused");
    CHECK(strstr(last_error, "mode = 7") && strstr(last_error, "1 (vehicle)"), "message: %s", last_error);
    CHECK(F.reset(a) == fmi3OK && F.setFloat64(a, &vr_fill, 1, &fill_a, 1) == fmi3OK &&
              F.setFloat64(a, &vr_ratio, 1, &ratio, 1) == fmi3OK,
          "reset and set again");
    CHECK(F.enterInit(a, false, 0.0, 0.0, true, 20.0) == fmi3OK && F.enterInit(b, false, 0.0, 0.0, true, 20.0) == fmi3OK,
          "enter init");
    CHECK(F.exitInit(a) == fmi3OK && F.exitInit(b) == fmi3OK, "exit init");
    for (k = 0; k < 600; k++) {
        fmi3Float64 steer = 0.1 * sin(0.4 * t);
        CHECK(F.setFloat64(a, &vr_steer, 1, &steer, 1) == fmi3OK && F.setFloat64(b, &vr_steer, 1, &steer, 1) == fmi3OK,
              "steer");
        CHECK(step(a, t, h) == fmi3OK && step(b, t, h) == fmi3OK, "doStep at %g", t);
        t += h;
        if (k == 499) CHECK(F.getState(a, &saved) == fmi3OK && saved, "get state");
        if (k >= 500) CHECK(F.getFloat64(a, &vr_roll, 1, &after_save[k - 500], 1) == fmi3OK, "get roll");
    }
    CHECK(F.getFloat64(a, &vr_roll, 1, &ra, 1) == fmi3OK && F.getFloat64(b, &vr_roll, 1, &rb, 1) == fmi3OK, "roll");
    CHECK(isfinite(ra) && isfinite(rb) && fabs(ra) > 1e-4 && ra != rb, "independent instances: %g vs %g", ra, rb);

    /* A bad fill in Step Mode: fmi3Error with the variable, the value and the limit; the fill is kept. */
    CHECK(F.setFloat64(b, &vr_fill, 1, &bad, 1) == fmi3Error, "fill 1.5 is refused");
    CHECK(strstr(last_error, "fill") && strstr(last_error, "1.5") && strstr(last_error, "[0, 1]"), "message: %s",
          last_error);
    CHECK(F.getFloat64(b, &vr_fill, 1, &kept, 1) == fmi3OK && kept == fill_b, "the fill is kept: %g", kept);

    /* Restore the saved state: the same 100 steps again give the same roll, bit for bit. */
    CHECK(F.setState(a, saved) == fmi3OK, "set state");
    {
        fmi3Float64 tt = 0.0;
        for (k = 0; k < 500; k++) tt += h;
        for (k = 0; k < 100; k++) {
            fmi3Float64 steer = 0.1 * sin(0.4 * tt);
            CHECK(F.setFloat64(a, &vr_steer, 1, &steer, 1) == fmi3OK, "steer");
            CHECK(step(a, tt, h) == fmi3OK, "doStep after restore at %g", tt);
            tt += h;
            CHECK(F.getFloat64(a, &vr_roll, 1, &after_restore[k], 1) == fmi3OK, "get roll");
        }
        CHECK(memcmp(after_save, after_restore, sizeof after_save) == 0, "restored run is bit-for-bit");
        /* Serialize the saved state and deserialize it into instance b (in the error state after the
         * bad fill: a restored state leaves it): b continues like a. */
        CHECK(F.serializedSize(a, saved, &size) == fmi3OK && size > 0, "serialized size");
        blob = malloc(size);
        CHECK(blob && F.serialize(a, saved, blob, size) == fmi3OK, "serialize");
        CHECK(F.deserialize(b, blob, size, &restored) == fmi3OK && restored, "deserialize");
        blob[size / 2] ^= 0x5a;
        {
            fmi3FMUState corrupt = NULL;
            CHECK(F.deserialize(b, blob, size, &corrupt) == fmi3Error, "a corrupted blob is refused");
        }
        free(blob);
        CHECK(F.setState(b, restored) == fmi3OK, "set state in b");
        tt = 0.0;
        for (k = 0; k < 500; k++) tt += h;
        for (k = 0; k < 100; k++) {
            fmi3Float64 steer = 0.1 * sin(0.4 * tt), r;
            CHECK(F.setFloat64(b, &vr_steer, 1, &steer, 1) == fmi3OK, "steer");
            CHECK(step(b, tt, h) == fmi3OK, "doStep in b at %g", tt);
            tt += h;
            CHECK(F.getFloat64(b, &vr_roll, 1, &r, 1) == fmi3OK && r == after_save[k], "b continues bit-for-bit at %d",
                  k);
        }
    }
    CHECK(F.freeState(a, &saved) == fmi3OK && F.freeState(b, &restored) == fmi3OK, "free states");
    CHECK(F.terminate(a) == fmi3OK && F.terminate(b) == fmi3OK, "terminate");
    F.freeInstance(a);
    F.freeInstance(b);
    F.freeInstance(NULL);
    dlclose(lib);
    if (failures) {
        fprintf(stderr, "fmi3_host: %d check(s) failed\n", failures);
        return 1;
    }
    printf("fmi3_host: two instances, bad input, save/restore and serialization: all checks passed\n");
    return 0;
}
