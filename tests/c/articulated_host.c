/* C host for the tractor tank-semitrailer of the tanker-slosh C API (tanker_articulated_*,
 * docs/model.md section 8): a user's own semitrailer set by the FMU's parameter names
 * (tanker_articulated_params_set), the default inputs and a paper tank, a run in mode roll_plane at
 * 0.6 g (above its rollover threshold) up to the first wheel lift, with per-axle `lifted`
 * consistent with the load-transfer ratios, `valid` = 0 from then on and the loss of validity as
 * the last warning; a warning of the semitrailer's own masses at creation; bad values and NULL
 * pointers refused with messages naming the variable; Magic Formula tyres that slide on a slippery
 * road. Run under valgrind by scripts/test_c.sh. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "tanker_slosh.h"

#include "check.h"

static void own_parameters(void) {
    TankerArticulatedParams p, kept;
    CHECK(tanker_articulated_params_default(&p) == TANKER_OK, "params_default");
    CHECK(tanker_articulated_params_set(&p, "semitrailer.k_f3", 250e3) == TANKER_OK, "set k_f3");
    CHECK(tanker_articulated_params_set(&p, "semitrailer.cornering_stiffness_3", 7e5) == TANKER_OK,
          "set cornering_stiffness_3");
    CHECK(p.roll.k_f3 == 250e3 && p.yaw.cornering_stiffness[2] == 7e5, "fields set: %g %g",
          p.roll.k_f3, p.yaw.cornering_stiffness[2]);
    kept = p;
    CHECK(tanker_articulated_params_set(&p, "semitrailer.t_3", 20.0) == TANKER_INVALID_ARGUMENT,
          "t_3 = 20 refused");
    CHECK(strstr(tanker_last_error(), "semitrailer.t_3 = 20 is invalid") != NULL, "message: %s",
          tanker_last_error());
    CHECK(tanker_articulated_params_set(&p, "no.such", 1.0) == TANKER_INVALID_ARGUMENT,
          "unknown name refused");
    CHECK(strstr(tanker_last_error(), "no.such") != NULL, "message: %s", tanker_last_error());
    /* (roll and yaw are all doubles, no padding: compared byte for byte.) */
    CHECK(memcmp(&p.roll, &kept.roll, sizeof p.roll) == 0 &&
              memcmp(&p.yaw, &kept.yaw, sizeof p.yaw) == 0,
          "a refused set changes nothing");
    CHECK(tanker_articulated_params_set(NULL, "semitrailer.k_f3", 1.0) == TANKER_NULL_POINTER,
          "NULL params");
    CHECK(tanker_articulated_params_set(&p, NULL, 1.0) == TANKER_NULL_POINTER, "NULL name");
}

static void lift_and_validity(void) {
    TankerArticulatedParams p;
    TankerArticulatedInputs u;
    TankerArticulatedOutputs o;
    TankerArticulatedModel *m = NULL;
    int k, i, lifted = 0, was_invalid = 0;
    CHECK(tanker_articulated_params_tank(TANKER_T3, &p) == TANKER_OK, "params_tank");
    p.mode = TANKER_MODE_ROLL_PLANE;
    CHECK(tanker_articulated_inputs_default(&u) == TANKER_OK, "inputs_default");
    CHECK(u.fills[0] == 0.6 && u.fills[3] == 0.6 && u.steer == 0.0, "default inputs");
    u.a_y = 0.6 * 9.81;
    CHECK(tanker_articulated_new(&p, &u, &m) == TANKER_OK && m, "new: %s", tanker_last_error());
    if (!m) return;
    CHECK(strcmp(tanker_articulated_last_warning(m), "") == 0, "no warning at creation: %s",
          tanker_articulated_last_warning(m));
    for (k = 0; k < 3000 && !lifted; k++) {
        int any = 0;
        CHECK(tanker_articulated_step(m, 1e-3, &u, &o) == TANKER_OK, "step %d: %s", k,
              tanker_articulated_last_error(m));
        for (i = 0; i < 3; i++) {
            CHECK(o.lifted[i] == (fabs(o.load_transfer_ratios[i]) >= 1.0), "lifted[%d] at %g s", i,
                  o.time);
            any |= o.lifted[i];
        }
        CHECK(o.wheel_lift == any, "wheel_lift is any axle's lift at %g s", o.time);
        if (!o.valid) was_invalid = 1;
        if (o.wheel_lift) {
            lifted = 1;
            CHECK(!o.valid, "a lifted wheel is not valid");
        }
    }
    CHECK(lifted && was_invalid, "0.6 g lifts a wheel (lifted %d, invalid %d)", lifted, was_invalid);
    CHECK(strstr(tanker_articulated_last_warning(m), "leaves its range of validity") != NULL,
          "warning: %s", tanker_articulated_last_warning(m));
    tanker_articulated_free(m);
    tanker_articulated_free(NULL);
    CHECK(strcmp(tanker_articulated_last_warning(NULL), "") == 0, "NULL model: no warning");
}

static void own_masses_warning(void) {
    TankerArticulatedParams p;
    TankerArticulatedModel *m = NULL;
    CHECK(tanker_articulated_params_default(&p) == TANKER_OK, "params_default");
    p.roll.liquid_density = 3000.0;
    CHECK(tanker_articulated_new(&p, NULL, &m) == TANKER_OK && m, "new: %s", tanker_last_error());
    if (!m) return;
    CHECK(strstr(tanker_articulated_last_warning(m), "full liquid mass / empty vehicle mass = 5.2") !=
              NULL,
          "warning: %s", tanker_articulated_last_warning(m));
    tanker_articulated_free(m);
    CHECK(tanker_articulated_params_tank(9, &p) == TANKER_INVALID_ARGUMENT, "tank 9 refused");
    CHECK(strstr(tanker_last_error(), "tank = 9") != NULL, "message: %s", tanker_last_error());
}

/* The Magic Formula tyres (docs/model.md 11.4): linear by default; with tyres = magic_formula on a
 * road of friction 0.2 a 0.1 rad road-wheel step slides (sliding = 1) and lifts no wheel. */
static void magic_formula_tyres_slide(void) {
    TankerArticulatedParams p;
    TankerArticulatedInputs u;
    TankerArticulatedOutputs o;
    TankerArticulatedModel *m = NULL;
    int slid = 0, lifted = 0;
    CHECK(tanker_articulated_params_default(&p) == TANKER_OK, "params_default");
    CHECK(p.tyres == TANKER_TYRES_LINEAR && p.road_friction == 1.0 && p.tyres_per_side[0] == 1 &&
              p.tyres_per_side[1] == 4 && p.tyres_per_side[2] == 4,
          "default tyres: %d %g %u %u %u", p.tyres, p.road_friction, p.tyres_per_side[0],
          p.tyres_per_side[1], p.tyres_per_side[2]);
    p.tyres = TANKER_TYRES_MAGIC_FORMULA;
    p.road_friction = 0.2;
    CHECK(tanker_articulated_inputs_default(&u) == TANKER_OK, "inputs_default");
    u.steer = 0.1;
    CHECK(tanker_articulated_new(&p, &u, &m) == TANKER_OK && m, "new: %s", tanker_last_error());
    if (!m) return;
    for (int k = 0; k < 1500; k++) {
        CHECK(tanker_articulated_step(m, 1e-3, &u, &o) == TANKER_OK, "step %d: %s", k,
              tanker_articulated_last_error(m));
        slid |= o.sliding;
        lifted |= o.wheel_lift;
    }
    CHECK(slid && !lifted, "friction 0.2 slides (slid %d, lifted %d)", slid, lifted);
    tanker_articulated_free(m);
    p.tyres_per_side[2] = 0;
    CHECK(tanker_articulated_new(&p, &u, &m) == TANKER_INVALID_ARGUMENT, "0 tyres refused");
    CHECK(strstr(tanker_last_error(), "tyres_per_side_3") != NULL, "message: %s",
          tanker_last_error());
}

int main(void) {
    own_parameters();
    lift_and_validity();
    own_masses_warning();
    magic_formula_tyres_slide();
    if (failures) {
        fprintf(stderr, "%d check(s) failed\n", failures);
        return 1;
    }
    puts("articulated_host: ok");
    return 0;
}
