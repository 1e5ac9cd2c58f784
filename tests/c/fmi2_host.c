/* A minimal FMI 2.0 master in C: loads binaries/linux64/TankerSlosh.so (binaries/win64/TankerSlosh.dll
 * when built for Windows) from an unzipped FMU (argv[1]), and for the interface argv[2] ("cs", the
 * default; the only one so far) runs two instances at once (instantiate -> setup -> init -> doStep
 * loop -> terminate -> free) and checks FMU state save/restore and serialization bit-for-bit. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char *fmi2String;
typedef char fmi2Byte;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
typedef void *(*fmi2CallbackAllocateMemory)(size_t, size_t);
typedef void (*fmi2CallbackFreeMemory)(void *);
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment, fmi2Status);
typedef struct {
    fmi2CallbackLogger logger;
    fmi2CallbackAllocateMemory allocateMemory;
    fmi2CallbackFreeMemory freeMemory;
    fmi2StepFinished stepFinished;
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

typedef fmi2Component (*Instantiate)(fmi2String, fmi2Type, fmi2String, fmi2String, const fmi2CallbackFunctions *,
                                     fmi2Boolean, fmi2Boolean);
typedef void (*FreeInstance)(fmi2Component);
typedef fmi2Status (*SetupExperiment)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real);
typedef fmi2Status (*Simple)(fmi2Component);
typedef fmi2Status (*GetReal)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *);
typedef fmi2Status (*SetReal)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Real *);
typedef fmi2Status (*DoStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
typedef fmi2Status (*GetState)(fmi2Component, fmi2FMUstate *);
typedef fmi2Status (*SetState)(fmi2Component, fmi2FMUstate);
typedef fmi2Status (*FreeState)(fmi2Component, fmi2FMUstate *);
typedef fmi2Status (*SerializedSize)(fmi2Component, fmi2FMUstate, size_t *);
typedef fmi2Status (*Serialize)(fmi2Component, fmi2FMUstate, fmi2Byte *, size_t);
typedef fmi2Status (*DeSerialize)(fmi2Component, const fmi2Byte *, size_t, fmi2FMUstate *);

static struct {
    Instantiate instantiate;
    FreeInstance freeInstance;
    SetupExperiment setupExperiment;
    Simple enterInit, exitInit, terminate, reset;
    GetReal getReal;
    SetReal setReal;
    DoStep doStep;
    GetState getState;
    SetState setState;
    FreeState freeState;
    SerializedSize serializedSize;
    Serialize serialize;
    DeSerialize deSerialize;
} F;

#include "check.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    va_list ap;
    (void)env;
    if (status == fmi2OK) return;
    fprintf(stderr, "[%s %d %s] ", name, (int)status, category);
    va_start(ap, message);
    vfprintf(stderr, message, ap);
    va_end(ap);
    fprintf(stderr, "\n");
}

#include "fmu_host.h"

int main(int argc, char **argv) {
    char path[4096], guid[128], uri[4200];
    char *xml;
    void *lib;
    const fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component a, b;
    fmi2ValueReference vr_steer, vr_fill, vr_roll, vr_ratio;
    fmi2Real t = 0.0, h = 0.01, fill_a = 0.6, fill_b = 0.3, ratio = 20.0, ra = 0, rb = 0;
    fmi2FMUstate saved = NULL, restored = NULL;
    fmi2Real after_save[100], after_restore[100];
    size_t size = 0;
    fmi2Byte *blob;
    int k;

    if (argc < 2 || (argc > 2 && strcmp(argv[2], "cs") != 0)) {
        fprintf(stderr, "usage: %s UNZIPPED_FMU_DIR [cs]\n", argv[0]);
        return 2;
    }
    snprintf(path, sizeof path, "%s/modelDescription.xml", argv[1]);
    xml = read_file(path);
    if (!xml || !attribute_after(xml, "<fmiModelDescription", "guid", guid, sizeof guid)) {
        fprintf(stderr, "cannot read the guid from %s\n", path);
        return 2;
    }
    vr_steer = vr_of(xml, "steer");
    vr_fill = vr_of(xml, "fill");
    vr_roll = vr_of(xml, "roll_angle");
    vr_ratio = vr_of(xml, "steering_ratio");
    free(xml);

    snprintf(path, sizeof path, "%s/binaries/" FMU_PLATFORM "/TankerSlosh" FMU_EXTENSION, argv[1]);
    lib = lib_open(path);
    if (!lib) return 2;
    *(void **)&F.instantiate = sym(lib, "fmi2Instantiate");
    *(void **)&F.freeInstance = sym(lib, "fmi2FreeInstance");
    *(void **)&F.setupExperiment = sym(lib, "fmi2SetupExperiment");
    *(void **)&F.enterInit = sym(lib, "fmi2EnterInitializationMode");
    *(void **)&F.exitInit = sym(lib, "fmi2ExitInitializationMode");
    *(void **)&F.terminate = sym(lib, "fmi2Terminate");
    *(void **)&F.reset = sym(lib, "fmi2Reset");
    *(void **)&F.getReal = sym(lib, "fmi2GetReal");
    *(void **)&F.setReal = sym(lib, "fmi2SetReal");
    *(void **)&F.doStep = sym(lib, "fmi2DoStep");
    *(void **)&F.getState = sym(lib, "fmi2GetFMUstate");
    *(void **)&F.setState = sym(lib, "fmi2SetFMUstate");
    *(void **)&F.freeState = sym(lib, "fmi2FreeFMUstate");
    *(void **)&F.serializedSize = sym(lib, "fmi2SerializedFMUstateSize");
    *(void **)&F.serialize = sym(lib, "fmi2SerializeFMUstate");
    *(void **)&F.deSerialize = sym(lib, "fmi2DeSerializeFMUstate");

    snprintf(uri, sizeof uri, "file://%s/resources", argv[1]);
    CHECK(F.instantiate("x", fmi2CoSimulation, "{wrong-guid}", uri, &cb, 0, 0) == NULL, "a wrong GUID is refused");
    a = F.instantiate("a", fmi2CoSimulation, guid, uri, &cb, 0, 0);
    b = F.instantiate("b", fmi2CoSimulation, guid, uri, &cb, 0, 0);
    CHECK(a && b, "instantiate");
    if (!a || !b) return 1;
    CHECK(F.setReal(a, &vr_fill, 1, &fill_a) == fmi2OK, "fill a");
    /* Volume 0.3 is height 0.34, outside the fitted box of eq (39): a warning, once. */
    CHECK(F.setReal(b, &vr_fill, 1, &fill_b) == fmi2Warning, "fill b warns");
    CHECK(F.setReal(a, &vr_ratio, 1, &ratio) == fmi2OK && F.setReal(b, &vr_ratio, 1, &ratio) == fmi2OK, "ratio");
    CHECK(F.setupExperiment(a, 0, 0.0, 0.0, 1, 20.0) == fmi2OK && F.setupExperiment(b, 0, 0.0, 0.0, 1, 20.0) == fmi2OK,
          "setup");
    CHECK(F.enterInit(a) == fmi2OK && F.enterInit(b) == fmi2OK, "enter init");
    CHECK(F.exitInit(a) == fmi2OK && F.exitInit(b) == fmi2OK, "exit init");
    for (k = 0; k < 600; k++) {
        fmi2Real steer = 0.1 * sin(0.4 * t);
        CHECK(F.setReal(a, &vr_steer, 1, &steer) == fmi2OK && F.setReal(b, &vr_steer, 1, &steer) == fmi2OK, "steer");
        CHECK(F.doStep(a, t, h, 1) == fmi2OK && F.doStep(b, t, h, 1) == fmi2OK, "doStep at %g", t);
        t += h;
        if (k == 499) CHECK(F.getState(a, &saved) == fmi2OK && saved, "get state");
        if (k >= 500) CHECK(F.getReal(a, &vr_roll, 1, &after_save[k - 500]) == fmi2OK, "get roll");
    }
    CHECK(F.getReal(a, &vr_roll, 1, &ra) == fmi2OK && F.getReal(b, &vr_roll, 1, &rb) == fmi2OK, "roll");
    CHECK(isfinite(ra) && isfinite(rb) && fabs(ra) > 1e-4 && ra != rb, "independent instances: %g vs %g", ra, rb);

    /* Restore the saved state: the same 100 steps again give the same roll, bit for bit. */
    CHECK(F.setState(a, saved) == fmi2OK, "set state");
    {
        /* Recreate the time sequence the loop above used (t accumulated by += h). */
        fmi2Real tt = 0.0;
        for (k = 0; k < 500; k++) tt += h;
        for (k = 0; k < 100; k++) {
            fmi2Real steer = 0.1 * sin(0.4 * tt);
            CHECK(F.setReal(a, &vr_steer, 1, &steer) == fmi2OK, "steer");
            CHECK(F.doStep(a, tt, h, 1) == fmi2OK, "doStep after restore at %g", tt);
            tt += h;
            CHECK(F.getReal(a, &vr_roll, 1, &after_restore[k]) == fmi2OK, "get roll");
        }
        CHECK(memcmp(after_save, after_restore, sizeof after_save) == 0, "restored run is bit-for-bit");
        /* Serialize the saved state and deserialize it into instance b: b continues like a. */
        CHECK(F.serializedSize(a, saved, &size) == fmi2OK && size > 0, "serialized size");
        blob = malloc(size);
        CHECK(blob && F.serialize(a, saved, blob, size) == fmi2OK, "serialize");
        CHECK(F.deSerialize(b, blob, size, &restored) == fmi2OK && restored, "deserialize");
        blob[size / 2] ^= 0x5a;
        {
            fmi2FMUstate bad = NULL;
            CHECK(F.deSerialize(b, blob, size, &bad) == fmi2Error, "a corrupted blob is refused");
        }
        free(blob);
        CHECK(F.setState(b, restored) == fmi2OK, "set state in b");
        tt = 0.0;
        for (k = 0; k < 500; k++) tt += h;
        for (k = 0; k < 100; k++) {
            fmi2Real steer = 0.1 * sin(0.4 * tt), r;
            CHECK(F.setReal(b, &vr_steer, 1, &steer) == fmi2OK, "steer");
            CHECK(F.doStep(b, tt, h, 1) == fmi2OK, "doStep in b at %g", tt);
            tt += h;
            CHECK(F.getReal(b, &vr_roll, 1, &r) == fmi2OK && r == after_save[k], "b continues bit-for-bit at %d", k);
        }
    }
    CHECK(F.freeState(a, &saved) == fmi2OK && F.freeState(b, &restored) == fmi2OK, "free states");
    CHECK(F.terminate(a) == fmi2OK && F.terminate(b) == fmi2OK, "terminate");
    F.freeInstance(a);
    F.freeInstance(b);
    F.freeInstance(NULL);
    lib_close(lib);
    if (failures) {
        fprintf(stderr, "fmi2_host: %d check(s) failed\n", failures);
        return 1;
    }
    /* The final roll angles, for comparing one platform's binary with another's. */
    printf("fmi2_host: roll_angle a = %.17g b = %.17g\n", ra, rb);
    printf("fmi2_host: two instances, save/restore and serialization: all checks passed\n");
    return 0;
}
