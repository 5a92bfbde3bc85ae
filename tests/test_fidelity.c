/* The quick subset of issue 9's sweeps (the whole of them: tools/fidelity.py, docs/validation.md):
 * three vehicles of configs/vehicles/ in the J2114 scenario at 28, 34, 40 and 46 mph on concrete
 * and on soil, under the candidate physics (configs/physics/candidate.sets; docs/sequence.md). What
 * real rollovers show and the candidate must keep:
 * - every run ends at rest, within the published deceleration of rollovers, 0.3-0.6 g by launch
 *   speed^2 / (2 g travel) (issue 9: the published dolly tests 0.42-0.53 g, reconstruction texts
 *   0.36-0.44 g for the roll), and at least three runs in four inside 0.38-0.55 g;
 * - no part is ever deeper in the ground than a wheel's crush depth and a contact step's travel
 *   (0.15 m + 0.10 m), and soil rolls the vehicles at least as far as pavement (they dig in).
 * And under the default physics, the same runs: every one ends at rest and no impact adds energy,
 * neither in its planar model ("Is it an impact?") nor through its pulses over dt (an impact is
 * spent and ends first: docs/sequence.md; 29 of the 364 sweep runs had one before). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim/base/config.h"
#include "sim/rollover.h"
#include "tests/scenario_helpers.h"
#include "tests/test_helpers.h"

/* configs/physics/candidate.sets: one --set a line, '#' comments (tools/fidelity.py reads it too). */
#define MAX_CANDIDATE 32
static char k_candidate_text[MAX_CANDIDATE][128];

static int read_candidate(const char *sets[MAX_CANDIDATE])
{
    FILE *f = fopen(ROLLSIM_CONFIGS "/physics/candidate.sets", "r");
    if (!f) fail_msg("cannot open " ROLLSIM_CONFIGS "/physics/candidate.sets");
    int n = 0;
    char line[256];
    while (fgets(line, sizeof line, f) && n < MAX_CANDIDATE) {
        line[strcspn(line, "\r\n")] = '\0';
        const char *text = line + strspn(line, " \t");
        if (*text == '\0' || *text == '#') continue;
        snprintf(k_candidate_text[n], sizeof k_candidate_text[n], "%s", text);
        sets[n] = k_candidate_text[n];
        n++;
    }
    fclose(f);
    return n;
}

static const char *const k_vehicles[] = {"ford-explorer-1998", "honda-civic-1998", "gmc-yukon-2000"};
static const char *const k_surfaces[] = {"concrete", "soil"};
static const double k_speeds_mph[] = {28, 34, 40, 46};

typedef struct sweep_result {
    int runs, in_band, at_rest, adding_energy, spent;
    double decel_min, decel_max, deepest, roll_distance_sum;
} sweep_result;

static void run_one(const char *vehicle, const char *surface, double mph, bool candidate,
                    sweep_result *r)
{
    char text[512], speed[64], ground[64], err[512] = "";
    snprintf(text, sizeof text,
             "name: J2114, %s\ntype: dolly\nvehicle: %s/vehicles/%s.yaml\n"
             "launch: {speed: 31 mph, leading_side: driver}\n", vehicle, ROLLSIM_CONFIGS, vehicle);
    snprintf(speed, sizeof speed, "launch.speed=%gmph", mph);
    snprintf(ground, sizeof ground, "ground.surface=%s", surface);
    const char *sets[MAX_CANDIDATE + 2];
    int n = candidate ? read_candidate(sets) : 0;
    assert_true(!candidate || n >= 1);
    sets[n] = speed;
    sets[n + 1] = ground;
    rs_scenario *sc = scenario_from_text(text, sets, n + 2, err, sizeof err);
    if (!sc) fail_msg("%s", err);
    rs_run run = {0};
    if (rs_simulate(sc, &run) != 0) fail_msg("%s %s %g mph: %s", vehicle, surface, mph, run.error);
    const rs_outcome *o = &run.outcome;
    double v0 = mph * 0.44704, g = RS_STANDARD_GRAVITY;
    double decel = v0 * v0 / (2.0 * g * o->travel_distance);
    print_message("%-20s %-8s %2.0f mph: %2d quarter-turns, %-14s %.2f g, deepest %.3f m (%s)\n",
                  vehicle, surface, mph, o->quarter_turns, rs_rest_orientation_name(o->rest_orientation),
                  decel, o->max_penetration,
                  o->max_penetration_part >= 0 ? sc->vehicle.parts[o->max_penetration_part].name : "-");
    r->runs++;
    r->at_rest += o->end == RS_END_REST;
    r->in_band += decel >= 0.38 && decel <= 0.55;
    r->decel_min = fmin(r->decel_min, decel);
    r->decel_max = fmax(r->decel_max, decel);
    r->deepest = fmax(r->deepest, o->max_penetration);
    r->roll_distance_sum += o->roll_distance;
    for (int i = 0; i < run.impact_count; i++) {
        const rs_impact_record *rec = &run.impacts[i];
        r->adding_energy += rec->energy_dissipated < 0.0 || rec->result.energy_loss < 0.0;
        r->spent += rec->spent > 0.0;
    }
    rs_run_free(&run);
    free(sc);
}

static void test_candidate_subset(void **state)
{
    (void)state;
    sweep_result all = {0, 0, 0, 0, 0, INFINITY, -INFINITY, 0.0, 0.0};
    sweep_result per_surface[2] = {{0, 0, 0, 0, 0, INFINITY, -INFINITY, 0.0, 0.0},
                                   {0, 0, 0, 0, 0, INFINITY, -INFINITY, 0.0, 0.0}};
    for (int v = 0; v < 3; v++)
        for (int s = 0; s < 2; s++)
            for (int k = 0; k < 4; k++) {
                sweep_result one = {0, 0, 0, 0, 0, INFINITY, -INFINITY, 0.0, 0.0};
                run_one(k_vehicles[v], k_surfaces[s], k_speeds_mph[k], true, &one);
                sweep_result *into[2] = {&all, &per_surface[s]};
                for (int i = 0; i < 2; i++) {
                    into[i]->runs += one.runs;
                    into[i]->at_rest += one.at_rest;
                    into[i]->in_band += one.in_band;
                    into[i]->decel_min = fmin(into[i]->decel_min, one.decel_min);
                    into[i]->decel_max = fmax(into[i]->decel_max, one.decel_max);
                    into[i]->deepest = fmax(into[i]->deepest, one.deepest);
                    into[i]->roll_distance_sum += one.roll_distance_sum;
                }
            }
    print_message("%d runs: %d in 0.38-0.55 g, %.2f-%.2f g, deepest overlap %.3f m\n", all.runs,
                  all.in_band, all.decel_min, all.decel_max, all.deepest);
    assert_int_equal(all.at_rest, all.runs);
    assert_true(all.decel_min >= 0.3 && all.decel_max <= 0.6);
    assert_true(4 * all.in_band >= 3 * all.runs);
    assert_true(all.deepest < 0.15 + 0.10);
    /* soil decelerates at least as hard as pavement: no farther on average */
    assert_true(per_surface[1].roll_distance_sum <= 1.05 * per_surface[0].roll_distance_sum);
}

static void test_default_subset_adds_no_energy(void **state)
{
    (void)state;
    sweep_result all = {0, 0, 0, 0, 0, INFINITY, -INFINITY, 0.0, 0.0};
    for (int v = 0; v < 3; v++)
        for (int s = 0; s < 2; s++)
            for (int k = 0; k < 4; k++)
                run_one(k_vehicles[v], k_surfaces[s], k_speeds_mph[k], false, &all);
    print_message("default physics, %d runs: %d at rest, %d impacts adding energy, %d spent\n",
                  all.runs, all.at_rest, all.adding_energy, all.spent);
    assert_int_equal(all.at_rest, all.runs);
    assert_int_equal(all.adding_energy, 0);
}

static int setup(void **state)
{
    (void)state;
    rs_sim_init();
    rs_sim_thread_init();
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_candidate_subset),
        cmocka_unit_test(test_default_subset_adds_no_energy),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
