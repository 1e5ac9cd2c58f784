/* C host for the tanker-slosh C API: runs a serpentine in vehicle mode and compares the roll angle
 * with the CSV that `tanker simulate` wrote for the same maneuver (argv[1]); then calls every
 * function with NULL pointers and bad values and checks the statuses and messages; the
 * tractor-semitrailer's quasi-static thresholds and tilt table (tanker_semitrailer_tilt: above
 * section 3's threshold, axle 2 first and 3 last, the roll warning; a rigid vehicle at T / (2 h)
 * within 1%). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tanker_slosh.h"

#include "check.h"

/* Reads the roll_angle column of a CSV written by `tanker simulate`. */
static double *read_roll(const char *path, size_t *n) {
    FILE *f = fopen(path, "r");
    char line[4096];
    size_t cap = 1024, len = 0;
    int col = -1, i = 0;
    double *v;
    char *tok;
    if (!f) return NULL;
    if (!fgets(line, sizeof line, f)) { fclose(f); return NULL; }
    for (tok = strtok(line, ",\n"); tok; tok = strtok(NULL, ",\n"), i++)
        if (strcmp(tok, "roll_angle") == 0) col = i;
    if (col < 0) { fclose(f); return NULL; }
    v = malloc(cap * sizeof *v);
    while (v && fgets(line, sizeof line, f)) {
        i = 0;
        for (tok = strtok(line, ",\n"); tok && i < col; tok = strtok(NULL, ",\n")) i++;
        if (!tok) break;
        if (len == cap) {
            double *w = realloc(v, 2 * cap * sizeof *v);
            if (!w) { free(v); v = NULL; break; }
            v = w;
            cap *= 2;
        }
        v[len++] = strtod(tok, NULL);
    }
    fclose(f);
    *n = len;
    return v;
}

static void serpentine_matches_cli(const char *csv) {
    TankerParams p;
    TankerInputs u;
    TankerOutputs o;
    TankerModel *m = NULL;
    size_t n = 0, k;
    double worst = 0.0;
    double *roll = read_roll(csv, &n);
    CHECK(roll != NULL && n > 100, "cannot read %s", csv);
    if (!roll) return;
    CHECK(tanker_params_tank(TANKER_T3, &p) == TANKER_OK, "params");
    p.steering_ratio = 20.0;
    CHECK(tanker_inputs_default(&u) == TANKER_OK, "inputs");
    u.fill = 0.6;
    CHECK(tanker_model_new(&p, &u, &m) == TANKER_OK && m, "new: %s", tanker_last_error());
    CHECK(tanker_model_outputs(m, &o) == TANKER_OK, "outputs");
    for (k = 0; k < n; k++) {
        double d = fabs(o.roll_angle - roll[k]);
        if (d > worst) worst = d;
        if (k + 1 == n) break;
        u.steer = 0.1 * sin(0.4 * o.time);
        if (tanker_model_step(m, 0.01, &u, &o) != TANKER_OK) {
            CHECK(0, "step %lu: %s", (unsigned long)k, tanker_model_last_error(m));
            break;
        }
    }
    CHECK(worst <= 1e-9, "roll angle differs from tanker simulate by %g", worst);
    printf("serpentine: %lu rows, largest roll difference vs tanker simulate %.3g rad\n", (unsigned long)n, worst);
    tanker_model_free(m);
    free(roll);
}

static void nulls_and_bad_values(void) {
    TankerParams p;
    TankerInputs u;
    TankerOutputs o, o2;
    TankerPendulum pd;
    TankerModel *m = NULL;

    /* NULL pointers. */
    CHECK(tanker_params_default(NULL) == TANKER_NULL_POINTER, "params_default(NULL)");
    CHECK(tanker_params_tank(1, NULL) == TANKER_NULL_POINTER, "params_tank(NULL)");
    CHECK(tanker_inputs_default(NULL) == TANKER_NULL_POINTER, "inputs_default(NULL)");
    CHECK(tanker_params_default(&p) == TANKER_OK, "params_default");
    CHECK(tanker_inputs_default(&u) == TANKER_OK, "inputs_default");
    CHECK(tanker_model_new(NULL, &u, &m) == TANKER_NULL_POINTER && m == NULL, "new(NULL params)");
    CHECK(strstr(tanker_last_error(), "params") != NULL, "message: %s", tanker_last_error());
    CHECK(tanker_model_new(&p, &u, NULL) == TANKER_NULL_POINTER, "new(NULL out)");
    CHECK(tanker_model_step(NULL, 0.01, &u, &o) == TANKER_NULL_POINTER, "step(NULL model)");
    CHECK(tanker_model_outputs(NULL, &o) == TANKER_NULL_POINTER, "outputs(NULL)");
    CHECK(tanker_model_reset(NULL) == TANKER_NULL_POINTER, "reset(NULL)");
    CHECK(tanker_pendulum(1.0, 0.7, 5.3, 1000.0, 0.5, TANKER_SOURCE_PAPER, NULL) == TANKER_NULL_POINTER, "pendulum(NULL)");
    tanker_model_free(NULL);
    CHECK(tanker_model_last_error(NULL) != NULL, "last_error(NULL)");

    /* Bad parameters. */
    p.truck.sprung_mass = -1.0;
    CHECK(tanker_model_new(&p, &u, &m) == TANKER_INVALID_ARGUMENT && m == NULL, "negative mass");
    CHECK(strstr(tanker_last_error(), "vehicle.sprung_mass = -1") != NULL, "message: %s", tanker_last_error());
    tanker_params_default(&p);
    p.mode = (TankerMode)7;
    CHECK(tanker_model_new(&p, &u, &m) == TANKER_INVALID_ARGUMENT, "mode 7");
    CHECK(strstr(tanker_last_error(), "mode = 7") != NULL, "message: %s", tanker_last_error());
    tanker_params_default(&p);
    p.tank_half_width = NAN;
    CHECK(tanker_model_new(&p, &u, &m) == TANKER_INVALID_ARGUMENT, "NaN width");
    CHECK(strstr(tanker_last_error(), "tank_half_width") != NULL, "message: %s", tanker_last_error());
    CHECK(tanker_params_tank(9, &p) == TANKER_INVALID_ARGUMENT, "tank 9");
    CHECK(strstr(tanker_last_error(), "tank = 9") != NULL, "message: %s", tanker_last_error());
    u.fill = 1.5;
    tanker_params_default(&p);
    CHECK(tanker_model_new(&p, &u, &m) == TANKER_INVALID_ARGUMENT, "fill 1.5 at creation");
    CHECK(tanker_pendulum(1.0, 0.7, 5.3, 1000.0, -0.1, TANKER_SOURCE_PAPER, &pd) == TANKER_INVALID_ARGUMENT, "pendulum fill");
    CHECK(tanker_pendulum(-1.0, 0.7, 5.3, 1000.0, 0.5, TANKER_SOURCE_MODAL, &pd) == TANKER_INVALID_ARGUMENT, "pendulum a");
    CHECK(tanker_pendulum(1.0, 0.7, 5.3, 1000.0, 0.5, 3, &pd) == TANKER_INVALID_ARGUMENT, "source 3");
    CHECK(strstr(tanker_last_error(), "pendulum_source = 3") != NULL, "message: %s", tanker_last_error());
    CHECK(tanker_pendulum(1.0705, 0.7137, 5.3, 1000.0, 0.6, TANKER_SOURCE_PAPER, &pd) == TANKER_OK, "pendulum ok");
    CHECK(pd.pendulum_mass > 0.0 && pd.fixed_mass > 0.0 && pd.frequency_hz > 0.0, "pendulum values");
    {
        TankerPendulum pm;
        CHECK(tanker_pendulum(1.0705, 0.7137, 5.3, 1000.0, 0.6, TANKER_SOURCE_MODAL, &pm) == TANKER_OK, "modal");
        CHECK(fabs(pm.b_p - pd.b_p) < 0.03 * 0.7137, "modal b_p %g vs paper %g", pm.b_p, pd.b_p);
    }

    /* Bad inputs on a live model: error status, message, state kept. */
    tanker_inputs_default(&u);
    CHECK(tanker_model_new(&p, &u, &m) == TANKER_OK && m, "new");
    u.steer = 0.05;
    CHECK(tanker_model_step(m, 0.5, &u, &o) == TANKER_OK, "step");
    CHECK(tanker_model_step(m, 0.01, NULL, &o2) == TANKER_NULL_POINTER, "step(NULL inputs)");
    u.fill = 1.5;
    CHECK(tanker_model_step(m, 0.01, &u, &o2) == TANKER_INVALID_ARGUMENT, "fill 1.5");
    CHECK(strstr(tanker_model_last_error(m), "fill = 1.5") != NULL, "message: %s", tanker_model_last_error(m));
    u.fill = 0.6;
    u.steer = INFINITY;
    CHECK(tanker_model_step(m, 0.01, &u, &o2) == TANKER_INVALID_ARGUMENT, "steer inf");
    u.steer = 0.05;
    CHECK(tanker_model_step(m, -0.01, &u, &o2) == TANKER_INVALID_ARGUMENT, "dt < 0");
    CHECK(strstr(tanker_model_last_error(m), "step size = -0.01") != NULL, "message: %s", tanker_model_last_error(m));
    CHECK(tanker_model_step(m, NAN, &u, &o2) == TANKER_INVALID_ARGUMENT, "dt NaN");
    CHECK(tanker_model_outputs(m, &o2) == TANKER_OK, "outputs");
    CHECK(o.time == o2.time && o.roll_angle == o2.roll_angle && o.roll_rate == o2.roll_rate &&
              o.yaw_rate == o2.yaw_rate && o.sideslip == o2.sideslip && o.pendulum_angle == o2.pendulum_angle &&
              o.pendulum_rate == o2.pendulum_rate && o.slosh_force == o2.slosh_force,
          "state kept after errors");
    CHECK(tanker_model_reset(m) == TANKER_OK, "reset");
    CHECK(tanker_model_outputs(m, &o2) == TANKER_OK && o2.time == 0.0 && o2.roll_angle == 0.0, "reset to rest");
    tanker_model_free(m);
}

static void thresholds(void) {
    TankerSemitrailerParams v;
    TankerThreshold o, q, i;
    CHECK(tanker_semitrailer_default(NULL) == TANKER_NULL_POINTER, "semitrailer_default(NULL)");
    CHECK(tanker_semitrailer_default(&v) == TANKER_OK, "semitrailer_default");
    CHECK(tanker_threshold(&v, TANKER_T3, 0.5, TANKER_METHOD_ORDINARY, 0, &o) == TANKER_OK, "ordinary");
    CHECK(tanker_threshold(&v, TANKER_T3, 0.5, TANKER_METHOD_QUASI_STATIC, 0, &q) == TANKER_OK, "quasi-static");
    CHECK(tanker_threshold(&v, TANKER_T3, 0.5, TANKER_METHOD_IMPROVED, 0, &i) == TANKER_OK, "improved");
    CHECK(o.a_y > q.a_y && q.a_y > 0.0 && i.a_y > 0.0 && o.a_y < o.rigid_limit, "thresholds %g %g %g (rigid %g)",
          o.a_y, q.a_y, i.a_y, o.rigid_limit);
    CHECK(q.both_lifted == 1 && q.lift_events >= 2 && q.lift_axle[0] > 0, "lift sequence");
    printf("thresholds T3 at 50%% volume: ordinary %.4f g, quasi-static %.4f g, improved %.4f g\n", o.a_y, q.a_y, i.a_y);
    CHECK(tanker_threshold(NULL, TANKER_T3, 0.5, 2, 0, &q) == TANKER_NULL_POINTER, "threshold(NULL params)");
    CHECK(tanker_threshold(&v, TANKER_T3, 0.5, 2, 0, NULL) == TANKER_NULL_POINTER, "threshold(NULL out)");
    CHECK(tanker_threshold(&v, 0, 0.5, 2, 0, &q) == TANKER_INVALID_ARGUMENT, "tank 0");
    CHECK(tanker_threshold(&v, TANKER_T3, 0.5, 9, 0, &q) == TANKER_INVALID_ARGUMENT, "method 9");
    CHECK(strstr(tanker_last_error(), "method = 9") != NULL, "message: %s", tanker_last_error());
    CHECK(tanker_threshold(&v, TANKER_T3, 1.5, 2, 0, &q) == TANKER_INVALID_ARGUMENT, "fill 1.5");
    CHECK(strstr(tanker_last_error(), "1.5") != NULL, "message: %s", tanker_last_error());
    v.m_t = -100.0;
    CHECK(tanker_threshold(&v, TANKER_T3, 0.5, 2, 0, &q) == TANKER_INVALID_ARGUMENT, "negative mass");
    CHECK(strstr(tanker_last_error(), "m_t") != NULL, "message: %s", tanker_last_error());
}

static void semitrailer_tilt(void) {
    TankerSemitrailerParams v;
    TankerSemitrailerTilt t, r;
    TankerThreshold q;
    CHECK(tanker_semitrailer_default(&v) == TANKER_OK, "semitrailer_default");
    CHECK(tanker_threshold(&v, TANKER_T3, 0.6, TANKER_METHOD_QUASI_STATIC, 0, &q) == TANKER_OK,
          "threshold");
    CHECK(tanker_semitrailer_tilt(&v, TANKER_T3, 0.6, TANKER_METHOD_QUASI_STATIC, 0, &t) ==
              TANKER_OK,
          "semitrailer_tilt: %s", tanker_last_error());
    /* Every stiffness counts 1 / cos(angle) times on the table: above the steady turn, by 4.1%. */
    CHECK(t.steady_turn == q.a_y && t.tan_tilt > 1.040 * q.a_y && t.tan_tilt < 1.042 * q.a_y,
          "tilt tan %.6f against section 3's %.6f g", t.tan_tilt, q.a_y);
    CHECK(fabs(tan(t.angle) - t.tan_tilt) < 1e-15 && t.tan_tilt < 0.7 * t.rigid_t_over_2h,
          "angle %.6f rad, tan %.6f, T/(2h) %.6f", t.angle, t.tan_tilt, t.rigid_t_over_2h);
    CHECK(t.first_lift_axle == 2 && t.last_lift_axle == 3 && t.first_lift_angle < t.angle &&
              t.lifted[0] == 0 && t.lifted[1] == 1 && t.lifted[2] == 1 && t.peaked == 0,
          "axle %d first at %.6f rad, axle %d last", t.first_lift_axle, t.first_lift_angle,
          t.last_lift_axle);
    CHECK(t.valid == 0 && strstr(t.invalid_reason, "roll angle above 0.2 rad") != NULL,
          "reason: %s", t.invalid_reason);
    printf("tilt table of the tractor-semitrailer, T3 at 60%% volume: %.4f deg, tan %.4f (section 3: "
           "%.4f g)\n",
           t.angle * 180.0 / 3.141592653589793, t.tan_tilt, q.a_y);
    /* A rigid vehicle with equal tracks and a rigid liquid tilts at T / (2 h). */
    v.k_f1 *= 1e6;
    v.k_f2 *= 1e6;
    v.k_f3 *= 1e6;
    v.k_t1 *= 1e6;
    v.k_t2 *= 1e6;
    v.k_t3 *= 1e6;
    v.k_tr *= 1e6;
    v.k_c *= 1e6;
    v.t_1 = v.t_2 = v.t_3 = 1.83;
    CHECK(tanker_semitrailer_tilt(&v, TANKER_T3, 0.6, TANKER_METHOD_ORDINARY, 0, &r) == TANKER_OK,
          "rigid semitrailer_tilt: %s", tanker_last_error());
    CHECK(fabs(r.tan_tilt / r.rigid_t_over_2h - 1.0) < 0.01 &&
              fabs(r.rigid_t_over_2h - 1.83 / (2.0 * r.cg_height)) < 1e-12,
          "rigid tilt %.6f against T/(2h) %.6f", r.tan_tilt, r.rigid_t_over_2h);
    CHECK(tanker_semitrailer_tilt(&v, TANKER_T3, 0.6, TANKER_METHOD_IMPROVED, 0, &r) ==
              TANKER_INVALID_ARGUMENT,
          "improved refused");
    CHECK(strstr(tanker_last_error(), "method") != NULL, "message: %s", tanker_last_error());
    CHECK(tanker_semitrailer_tilt(&v, TANKER_T3, 1.5, TANKER_METHOD_ORDINARY, 0, &r) ==
              TANKER_INVALID_ARGUMENT,
          "fill 1.5");
    CHECK(strstr(tanker_last_error(), "1.5") != NULL, "message: %s", tanker_last_error());
    CHECK(tanker_semitrailer_tilt(NULL, TANKER_T3, 0.6, 2, 0, &r) == TANKER_NULL_POINTER,
          "semitrailer_tilt(NULL params)");
    CHECK(tanker_semitrailer_tilt(&v, TANKER_T3, 0.6, 2, 0, NULL) == TANKER_NULL_POINTER,
          "semitrailer_tilt(NULL out)");
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: %s SERPENTINE.csv\n", argv[0]);
        return 2;
    }
    serpentine_matches_cli(argv[1]);
    nulls_and_bad_values();
    thresholds();
    semitrailer_tilt();
    if (failures) {
        fprintf(stderr, "capi_host: %d check(s) failed\n", failures);
        return 1;
    }
    printf("capi_host: all checks passed\n");
    return 0;
}
