/* Timing host: a minimal FMI 2.0 co-simulation master in C (as tests/c/fmi2_host.c, without the
 * checks) that runs the benches' serpentine (steer 0.1 sin(0.4 t) rad, steering_ratio 20, fill 0.6)
 * at 1 ms communication steps: fmi2SetReal steer, fmi2DoStep, fmi2GetReal roll_angle and
 * load_transfer_ratio each step. Prints the wall time of the stepping loop (instantiate to free
 * excluded) and the real-time factor.
 *   fmi2_timing <unzipped FMU dir> <seconds> [repeats]
 * Value references are read from modelDescription.xml by name. */
#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef void *fmi2Component;
typedef unsigned int fmi2ValueReference;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef struct {
    void *logger, *allocateMemory, *freeMemory, *stepFinished, *componentEnvironment;
} fmi2CallbackFunctions;
typedef fmi2Component (*Instantiate)(const char *, int, const char *, const char *, const fmi2CallbackFunctions *, int, int);
typedef void (*FreeInstance)(fmi2Component);
typedef fmi2Status (*SetupExperiment)(fmi2Component, int, double, double, int, double);
typedef fmi2Status (*Simple)(fmi2Component);
typedef fmi2Status (*GetReal)(fmi2Component, const fmi2ValueReference *, size_t, double *);
typedef fmi2Status (*SetReal)(fmi2Component, const fmi2ValueReference *, size_t, const double *);
typedef fmi2Status (*DoStep)(fmi2Component, double, double, int);

#include "../../tests/c/fmu_host.h"

int main(int argc, char **argv) {
    if (argc < 3) { fprintf(stderr, "usage: %s <unzipped FMU> <seconds> [repeats]\n", argv[0]); return 2; }
    double seconds = atof(argv[2]);
    int repeats = argc > 3 ? atoi(argv[3]) : 5;
    char path[4096], guid[128];
    snprintf(path, sizeof path, "%s/modelDescription.xml", argv[1]);
    char *xml = read_file(path);
    if (!xml || !attribute_after(xml, "<fmiModelDescription", "guid", guid, sizeof guid)) { fprintf(stderr, "bad %s\n", path); return 2; }
    snprintf(path, sizeof path, "%s/binaries/linux64/TankerSlosh.so", argv[1]);
    void *lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 2; }
    Instantiate instantiate = (Instantiate)sym(lib, "fmi2Instantiate");
    FreeInstance freeInstance = (FreeInstance)sym(lib, "fmi2FreeInstance");
    SetupExperiment setup = (SetupExperiment)sym(lib, "fmi2SetupExperiment");
    Simple enterInit = (Simple)sym(lib, "fmi2EnterInitializationMode");
    Simple exitInit = (Simple)sym(lib, "fmi2ExitInitializationMode");
    Simple terminate = (Simple)sym(lib, "fmi2Terminate");
    GetReal getReal = (GetReal)sym(lib, "fmi2GetReal");
    SetReal setReal = (SetReal)sym(lib, "fmi2SetReal");
    DoStep doStep = (DoStep)sym(lib, "fmi2DoStep");
    fmi2ValueReference steer = vr_of(xml, "steer"), ratio = vr_of(xml, "steering_ratio"), fill = vr_of(xml, "fill");
    fmi2ValueReference outs[2] = {vr_of(xml, "roll_angle"), vr_of(xml, "load_transfer_ratio")};
    fmi2CallbackFunctions cb = {0};
    const double h = 1e-3;
    long n = lround(seconds / h);
    double best = 1e300, sum = 0, roll = 0;
    double walls[64];
    if (repeats > 64) repeats = 64;
    for (int r = 0; r < repeats; r++) {
        fmi2Component c = instantiate("timing", 1, guid, "file:///tmp", &cb, 0, 0);
        double v20 = 20.0, v06 = 0.6, y[2];
        if (!c || setup(c, 0, 0.0, 0.0, 0, 0.0) || setReal(c, &ratio, 1, &v20) || setReal(c, &fill, 1, &v06) ||
            enterInit(c) || exitInit(c)) { fprintf(stderr, "setup failed\n"); return 1; }
        struct timespec t0, t1;
        clock_gettime(CLOCK_MONOTONIC, &t0);
        for (long k = 0; k < n; k++) {
            double t = (double)k * h, s = 0.1 * sin(0.4 * t);
            if (setReal(c, &steer, 1, &s) || doStep(c, t, h, 1) || getReal(c, outs, 2, y)) {
                fprintf(stderr, "step %ld failed\n", k);
                return 1;
            }
        }
        clock_gettime(CLOCK_MONOTONIC, &t1);
        roll = y[0];
        terminate(c);
        freeInstance(c);
        double w = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
        walls[r] = w;
        sum += w;
        if (w < best) best = w;
    }
    /* median */
    for (int i = 1; i < repeats; i++)
        for (int j = i; j > 0 && walls[j] < walls[j - 1]; j--) { double x = walls[j]; walls[j] = walls[j - 1]; walls[j - 1] = x; }
    double med = walls[repeats / 2];
    printf("C host: %.0f s serpentine at 1 ms: median %.4f s wall (best %.4f, %d runs), real-time factor %.0fx, %.0f ns per step, final roll %.9e\n",
           seconds, med, best, repeats, seconds / med, 1e9 * med / (double)n, roll);
    (void)sum;
    free(xml);
    dlclose(lib);
    return 0;
}
