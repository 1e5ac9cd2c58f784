/* C host for the single unit through the wheel lift of the tanker-slosh C API (tanker_lift_*,
 * docs/model.md section 11): the default options (section 5's model), a rigid unit (rigid liquid,
 * stiff suspension) in mode roll_plane on a slow a_y ramp with unilateral contact, which first
 * lifts in the step where section 5's model (tanker_model_*) reaches |LTR| = 1 (the FMU's test,
 * tests/fmi2_wheel_lift.rs, checks that a_y against g T / (2 h) within 1%), lift heights 0
 * before the lift and rising past the two-inch line after it, rolled_over turning 1 and
 * valid 0 with the reason as the last warning, the step past lying on its side refused naming
 * unit_roll; bad options (road_friction 0 and 3, an unknown contact, a tyre count of 0) and NULL
 * pointers refused with messages naming the parameter; the tilt table (tanker_tilt) of the rigid
 * unit at T / (2 h) within 1% and of the paper's truck below it, a bad rate refused; the tip
 * threshold (tanker_lift_threshold) of the paper's truck in the 0.5 Hz lane change bracketed as
 * asked, its critical run tipped, the first lift below it. Run under valgrind by
 * scripts/test_c.sh. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "tanker_slosh.h"

#include "check.h"

static void rigid_params(TankerParams *p) {
    CHECK(tanker_params_tank(TANKER_T3, p) == TANKER_OK, "params_tank");
    p->mode = TANKER_MODE_ROLL_PLANE;
    p->rigid_liquid = 1;
    p->truck.roll_stiffness = 1e8;
    p->truck.roll_damping = 1e6;
}

static void ramp_tips(void) {
    TankerParams p;
    TankerInputs u;
    TankerLiftConfig c;
    TankerLiftOutputs o;
    TankerLiftModel *m = NULL;
    TankerModel *s5 = NULL;
    TankerOutputs o5;
    double lift_ay = -1.0, s5_ay = -1.0, max_lift = 0.0;
    int k, rolled = 0, ended = 0;
    rigid_params(&p);
    CHECK(tanker_inputs_default(&u) == TANKER_OK, "inputs_default");
    CHECK(tanker_lift_config_default(&c) == TANKER_OK, "lift_config_default");
    CHECK(c.contact == TANKER_CONTACT_BILATERAL && c.tyres == TANKER_TYRES_LINEAR &&
              c.road_friction == 1.0 && c.tyres_per_side_front == 1 && c.tyres_per_side_rear == 2,
          "default options");
    c.contact = TANKER_CONTACT_UNILATERAL;
    CHECK(tanker_lift_new(&p, &u, &c, &m) == TANKER_OK && m, "new: %s", tanker_last_error());
    CHECK(tanker_model_new(&p, &u, &s5) == TANKER_OK && s5, "model_new: %s", tanker_last_error());
    if (!m || !s5) return;
    for (k = 0; k < 20000; k++) {
        TankerStatus st;
        u.a_y = 0.1 * k * 0.01;
        st = tanker_lift_step(m, 0.01, &u, &o);
        if (st != TANKER_OK) {
            CHECK(st == TANKER_INVALID_ARGUMENT, "status %d", (int)st);
            CHECK(strstr(tanker_lift_last_error(m), "unit_roll") != NULL, "end: %s",
                  tanker_lift_last_error(m));
            ended = 1;
            break;
        }
        if (s5_ay < 0.0) {
            CHECK(tanker_model_step(s5, 0.01, &u, &o5) == TANKER_OK, "s5 step");
            if (o5.wheel_lift) s5_ay = u.a_y;
        }
        if (lift_ay < 0.0) {
            if (o.unit.wheel_lift) {
                lift_ay = o.unit.lateral_acceleration;
                CHECK(o.unit.valid == 1, "valid through the lift");
                CHECK(fabs(fabs(o.unit.load_transfer_ratio) - 1.0) < 1e-12, "LTR %g",
                      o.unit.load_transfer_ratio);
            } else {
                CHECK(o.lift_height[0] == 0.0 && o.lift_height[1] == 0.0, "no lift at t = %g",
                      o.unit.time);
            }
        }
        CHECK(o.lift_height[2] == 0.0 && o.lift_height[0] == o.lift_height[1], "axles");
        if (o.lift_height[0] > max_lift) max_lift = o.lift_height[0];
        if (!rolled && o.rolled_over) {
            rolled = 1;
            CHECK(o.unit.valid == 0, "rolled over: valid 0");
            CHECK(strstr(tanker_lift_last_warning(m), "rolled over") != NULL, "warning: %s",
                  tanker_lift_last_warning(m));
        }
    }
    CHECK(lift_ay > 0.0, "no lift");
    /* Section 5's model (bilateral) reaches |LTR| = 1 in the same step: its rigid unit's roll is
     * 1e-4 rad, so the two agree to the 1e-3 m/s^2 of a step. */
    CHECK(fabs(lift_ay - s5_ay) <= 1.5e-3, "lift at %g, section 5 at %g", lift_ay, s5_ay);
    CHECK(lift_ay > 4.0 && lift_ay < 7.0, "lift at %g m/s^2", lift_ay);
    CHECK(rolled && ended, "rolled %d ended %d", rolled, ended);
    CHECK(max_lift > 0.0508, "largest lift %g m", max_lift);
    CHECK(o.lifts == 1 && o.landings == 0, "lifts %u landings %u", o.lifts, o.landings);
    printf("lift_host: lift at a_y = %.4f m/s^2 (section 5: %.4f), largest lift %.3f m\n", lift_ay,
           s5_ay, max_lift);
    tanker_lift_free(m);
    tanker_model_free(s5);
}

static void refused(void) {
    TankerParams p;
    TankerLiftConfig c;
    TankerLiftModel *m = (TankerLiftModel *)&p;
    TankerLiftOutputs o;
    double bad[2] = {0.0, 3.0};
    int i;
    rigid_params(&p);
    for (i = 0; i < 2; i++) {
        CHECK(tanker_lift_config_default(&c) == TANKER_OK, "default");
        c.road_friction = bad[i];
        CHECK(tanker_lift_new(&p, NULL, &c, &m) == TANKER_INVALID_ARGUMENT && m == NULL,
              "road_friction %g refused", bad[i]);
        CHECK(strstr(tanker_last_error(), "road_friction") != NULL &&
                  strstr(tanker_last_error(), "(0, 2]") != NULL,
              "message: %s", tanker_last_error());
    }
    CHECK(tanker_lift_config_default(&c) == TANKER_OK, "default");
    *(int *)&c.contact = 3;
    CHECK(tanker_lift_new(&p, NULL, &c, &m) == TANKER_INVALID_ARGUMENT, "contact 3 refused");
    CHECK(strstr(tanker_last_error(), "contact") != NULL &&
              strstr(tanker_last_error(), "2 (unilateral)") != NULL,
          "message: %s", tanker_last_error());
    CHECK(tanker_lift_config_default(&c) == TANKER_OK, "default");
    c.tyres_per_side_front = 0;
    CHECK(tanker_lift_new(&p, NULL, &c, &m) == TANKER_INVALID_ARGUMENT, "0 tyres refused");
    CHECK(strstr(tanker_last_error(), "tyres_per_side.front") != NULL, "message: %s",
          tanker_last_error());
    CHECK(tanker_lift_config_default(&c) == TANKER_OK, "default");
    p.mode = TANKER_MODE_TANK;
    CHECK(tanker_lift_new(&p, NULL, &c, &m) == TANKER_INVALID_ARGUMENT, "mode tank refused");
    CHECK(strstr(tanker_last_error(), "mode") != NULL, "message: %s", tanker_last_error());
    CHECK(tanker_lift_new(NULL, NULL, &c, &m) == TANKER_NULL_POINTER, "NULL params");
    CHECK(tanker_lift_new(&p, NULL, NULL, &m) == TANKER_NULL_POINTER, "NULL lift");
    CHECK(tanker_lift_step(NULL, 0.01, NULL, &o) == TANKER_NULL_POINTER, "NULL model");
    CHECK(tanker_lift_outputs(NULL, &o) == TANKER_NULL_POINTER, "NULL model outputs");
    CHECK(tanker_lift_config_default(NULL) == TANKER_NULL_POINTER, "NULL out");
    tanker_lift_free(NULL);
}

static void tilt_and_threshold(void) {
    TankerParams p;
    TankerTilt t, r;
    TankerLiftConfig c;
    TankerInputs u;
    TankerLiftModel *m = NULL;
    TankerLiftThreshold tip, first;
    const double rate = 1.0 * 3.141592653589793 / 180.0; /* 1 deg/s: quasi-static enough */
    rigid_params(&p);
    CHECK(tanker_tilt(&p, 0.6, rate, &r) == TANKER_OK, "tilt rigid: %s", tanker_last_error());
    CHECK(fabs(r.tan_tilt / r.rigid_t_over_2h - 1.0) < 0.01, "rigid tilt %.4f against T/(2h) %.4f",
          r.tan_tilt, r.rigid_t_over_2h);
    CHECK(tanker_params_default(&p) == TANKER_OK, "params_default");
    CHECK(tanker_tilt(&p, 0.6, rate, &t) == TANKER_OK, "tilt: %s", tanker_last_error());
    CHECK(t.tan_tilt > 0.0 && t.tan_tilt < 0.9 * t.rigid_t_over_2h, "soft truck tilt %.4f",
          t.tan_tilt);
    CHECK(tanker_tilt(&p, 0.6, 0.0, &t) == TANKER_INVALID_ARGUMENT, "rate 0 refused");
    CHECK(strstr(tanker_last_error(), "tilt rate") != NULL, "message: %s", tanker_last_error());
    CHECK(tanker_tilt(&p, 0.6, rate, NULL) == TANKER_NULL_POINTER, "NULL out");
    CHECK(tanker_lift_config_default(&c) == TANKER_OK, "lift_config_default");
    c.contact = TANKER_CONTACT_UNILATERAL;
    CHECK(tanker_inputs_default(&u) == TANKER_OK, "inputs_default");
    u.fill = 0.5;
    CHECK(tanker_lift_new(&p, &u, &c, &m) == TANKER_OK, "lift_new: %s", tanker_last_error());
    if (!m) return;
    CHECK(tanker_lift_threshold(m, 7, 0.06, 0.5, 0.0, TANKER_CRITERION_TIP, 0.01, 1e-2, &tip) ==
              TANKER_OK,
          "threshold tip: %s", tanker_last_error());
    CHECK(tip.found == 1 && tip.end_state == TANKER_END_STATE_TIPPED &&
              tip.critical_steer - tip.safe_steer <= 1e-2 * tip.critical_steer,
          "tip at %.5f rad (safe %.5f), end state %d", tip.critical_steer, tip.safe_steer,
          tip.end_state);
    CHECK(tanker_lift_threshold(m, 7, 0.06, 0.5, 0.0, TANKER_CRITERION_FIRST_LIFT, 0.01, 1e-2,
                                &first) == TANKER_OK,
          "threshold first lift: %s", tanker_last_error());
    CHECK(first.found == 1 && first.critical_steer < 0.9 * tip.critical_steer,
          "first lift %.5f rad against the tip's %.5f", first.critical_steer, tip.critical_steer);
    CHECK(tanker_lift_threshold(m, 7, 1.2, 0.5, 0.0, 9, 0.01, 1e-3, &tip) ==
              TANKER_INVALID_ARGUMENT,
          "criterion 9 refused");
    CHECK(strstr(tanker_last_error(), "criterion") != NULL, "message: %s", tanker_last_error());
    printf("lift_host: tilt table tan %.4f (rigid unit %.4f, T/(2h) %.4f); lane change at fill 0.5: "
           "first lift %.4f rad, tip %.4f rad (%.3f g)\n",
           t.tan_tilt, r.tan_tilt, r.rigid_t_over_2h, first.critical_steer, tip.critical_steer,
           tip.threshold_g);
    tanker_lift_free(m);
}

int main(void) {
    ramp_tips();
    refused();
    tilt_and_threshold();
    if (failures) {
        fprintf(stderr, "%d failure(s)\n", failures);
        return 1;
    }
    printf("lift_host: all checks passed\n");
    return 0;
}
