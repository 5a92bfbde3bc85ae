/* Motion analysis of a measured or simulated rollover: what SAE 2008-01-0178 did with video
 * (docs/model.md section 4). From CG positions and Euler angles sampled every T seconds it
 * estimates, by centred differences over +-dt (the difference step), the velocities, rates,
 * accelerations, forces and kinetic energy, each with its uncertainty, finds the impacts and
 * measures each one in the form of the paper's Table 1.
 *
 * Pure computation: no I/O. SI units. World frame: x, y level, z up; angles z-y-x Euler (yaw,
 * then pitch, then roll), roll and yaw unwrapped (rs_unwrap_angles).
 *
 * The roll plane. The ground-plane velocity v_y is the CG velocity along
 *     t = (-sin yaw, cos yaw, 0),
 * the level direction square to the vehicle's heading, toward its left side: t = n x l with n the
 * ground normal (up) and l the heading (the vehicle's x axis projected on the ground), which is
 * how rollsim's impact model defines its roll plane (docs/model.md section 1, sim/rollover.c).
 * A driver's-side-leading roll has v_y > 0. In a J2114 trajectory that rollsim writes, yaw is
 * -90 deg and t is world +x, the dolly's direction of travel. The roll velocity w is the rate of
 * the roll angle; the pitch and yaw rates are the rates of those angles.
 *
 * Uncertainties. position_uncertainty and angle_uncertainty are the standard uncertainties of
 * each coordinate and angle of each sample, independent from sample to sample (tracking noise).
 * A centred difference of two independent samples then has
 *     dv = sqrt(2) dx / (2 dt),   da = sqrt(6) dx / (4 dt^2),   dw = sqrt(2) dtheta / (2 dt):
 * a = (x(t+2dt) - 2 x(t) + x(t-2dt)) / (4 dt^2) weighs its three samples 1, -2, 1. model.md's
 * dv = dx / (2 dt) and da = dx / (2 dt^2) are these for dx the uncertainty of a difference of
 * two positions, not of one; with per-sample noise they undercount by sqrt(2) and sqrt(6)/2. */
#ifndef ROLLSIM_SIM_ANALYSIS_H
#define ROLLSIM_SIM_ANALYSIS_H

#include <stdbool.h>
#include <stddef.h>

#include "sim/impact.h"
#include "sim/rollover.h"

/* A value and its standard uncertainty. */
typedef struct rs_measured {
    double value;
    double uncertainty;
} rs_measured;

/* One tracked pose. */
typedef struct rs_pose_sample {
    double time;                 /* s */
    double position[3];          /* CG, world, m */
    double roll, pitch, yaw;     /* rad */
    int line;                    /* the file line it came from, for messages (0: none) */
} rs_pose_sample;

/* What the energy needs: E = m/2 (v_xy^2 + v_z^2 + k_r^2 w_r^2 + k_p^2 w_p^2 + k_y^2 w_y^2). */
typedef struct rs_motion_body {
    double mass;                 /* kg; 0: not known, no energies */
    double gyration[3];          /* k_roll, k_pitch, k_yaw, m (sqrt(I/m)); 0 leaves a term out */
} rs_motion_body;

typedef struct rs_motion_def {
    double step;                 /* dt of the centred differences, s; rounded to whole periods */
    double position_uncertainty; /* m, per coordinate and sample */
    double angle_uncertainty;    /* rad, per angle and sample */
    double force_threshold;      /* F_vertical / W above which an impact is detected */
    double gravity;              /* m/s^2 */
    rs_motion_body body;
} rs_motion_def;

/* The paper's 40 ms step, a threshold of 1.5 W, standard gravity, no uncertainties, no body. */
rs_motion_def rs_default_motion_def(void);

/* ---- the formulas ---------------------------------------------------------------------- */

double rs_velocity_uncertainty(double position_uncertainty, double step);   /* sqrt2 dx/(2dt) */
double rs_acceleration_uncertainty(double position_uncertainty, double step); /* sqrt6 dx/4dt^2 */

/* E and dE = m sqrt(v_xy^2 dv_xy^2 + v_z^2 dv_z^2 + sum k^4 w^2 dw^2) (first order); rates
 * points to the roll, pitch and yaw rates. */
rs_measured rs_kinetic_energy(const rs_motion_body *body, rs_measured horizontal_speed,
                              rs_measured vertical_velocity, const rs_measured *rates);

/* after - before, with sqrt(d_before^2 + d_after^2): for estimates that share no sample. */
rs_measured rs_measured_change(rs_measured before, rs_measured after);

/* ---- the samples ----------------------------------------------------------------------- */

/* Removes the +-360 deg jumps of a wrapped roll or yaw (a step of more than 180 deg between
 * neighbours). Returns how many it removed; *first is the sample after the first (-1 if none). */
int rs_unwrap_roll(rs_pose_sample *samples, int count, int *first);
int rs_unwrap_yaw(rs_pose_sample *samples, int count, int *first);

/* Video timestamps written rounded (30 fps to the millisecond: 0.033, 0.067, 0.100 s) look
 * like uneven sampling. This puts each sample on its frame: t = t0 + round((t - t0) fps) / fps,
 * t0 the first sample's time. 0, *largest_shift the largest |change| (s); or -1 with err naming
 * the line when fps is not > 0 or a time lies more than a quarter frame off every frame, or two
 * samples fall on one frame. */
int rs_snap_to_frames(rs_pose_sample *samples, int count, double fps, double *largest_shift,
                      char *err, size_t errlen);

/* Where the sampling is not even: an interval within 2 % of T is even; within 2 % of n T it is a
 * gap of n - 1 missing samples; anything else is uneven. No estimate reaches across a break. */
typedef struct rs_sampling_break {
    int index;                   /* the sample after the break */
    int line;                    /* its line */
    double from, to;             /* s: the times either side */
    int missing;                 /* samples missing in a gap; 0: an uneven interval */
} rs_sampling_break;

typedef struct rs_sampling {
    double period;               /* T, s: the median interval */
    int gap_count, missing_count, uneven_count;
} rs_sampling;

/* Times must strictly increase (else -1 with err naming the line). Finds T and the breaks
 * (*breaks allocated, free() it; *break_count of them). At least 3 samples. */
int rs_check_sampling(const rs_pose_sample *samples, int count, rs_sampling *sampling,
                      rs_sampling_break **breaks, int *break_count, char *err, size_t errlen);

/* ---- the estimates --------------------------------------------------------------------- */

/* What the centred differences give at one sample. A velocity needs the samples one step
 * either side on even sampling, an acceleration two steps. */
typedef struct rs_motion_estimate {
    double time;
    bool has_velocity, has_acceleration, has_energy;
    rs_measured ground_velocity;          /* v_y = v.t, m/s */
    rs_measured longitudinal_velocity;    /* v.l, m/s (along the heading) */
    rs_measured horizontal_speed;         /* v_xy = |v level|, m/s */
    rs_measured vertical_velocity;        /* v_z, m/s */
    rs_measured rate[3];                  /* roll, pitch, yaw rates, rad/s */
    rs_measured ground_acceleration;      /* dv_y/dt, m/s^2 */
    rs_measured vertical_acceleration;    /* dv_z/dt, m/s^2 */
    rs_measured ground_force;             /* F_ground / W = a_ground / g */
    rs_measured vertical_force;           /* F_vertical / W = a_vertical / g + 1 */
    rs_measured kinetic_energy;           /* J, when the body has a mass */
} rs_motion_estimate;

typedef struct rs_motion_series {
    rs_sampling sampling;
    rs_sampling_break *breaks;
    int break_count;
    double step;                 /* the step used: step_samples T */
    int step_samples;            /* k */
    int count;
    rs_motion_estimate *estimates;   /* one per sample */
} rs_motion_series;

/* Checks the sampling and computes every estimate. 0, or -1 with err (bad times, too few
 * samples, a step shorter than one period, a bad definition). Free with rs_motion_series_free. */
int rs_analyze_motion(const rs_pose_sample *samples, int count, const rs_motion_def *def,
                      rs_motion_series *series, char *err, size_t errlen);
void rs_motion_series_free(rs_motion_series *series);

/* ---- impacts --------------------------------------------------------------------------- */

typedef struct rs_impact_window {
    double start, end;           /* s */
    bool cut;                    /* found with the force above the threshold where its estimate
                                    begins or ends (a break in the sampling, the data's ends):
                                    the impact may reach beyond the window, so it is not
                                    measured */
} rs_impact_window;

/* The impacts as the vertical force shows them: runs of samples with F_vertical / W above the
 * threshold. Runs at most one step apart are one impact; runs shorter than one step are
 * dropped (the force of independent position noise is uncorrelated between neighbouring
 * samples, so a noise spike is a sample or two; a real impact, smoothed over +-2 dt, is wider).
 * Writes up to max windows; returns how many there are. */
int rs_find_impact_windows(const rs_motion_series *series, double threshold,
                           rs_impact_window *windows, int max);

/* Roll-plane velocities with their uncertainties. */
typedef struct rs_roll_plane_measurement {
    rs_measured ground;          /* v_y, m/s */
    rs_measured vertical;        /* v_z, m/s */
    rs_measured roll_rate;       /* w, rad/s */
} rs_roll_plane_measurement;

/* One impact, as the paper's Table 1 gives it. The rule: the window runs from its first to its
 * last sample; the pre-impact values are taken one step before the window's start, the
 * post-impact values one step after its end. A velocity there averages the motion over +-dt, so
 * one step is the least margin that keeps every sample of the window out of the pre- and
 * post-impact velocities (half a step would still average in the first and last half step of
 * the impact). The changes span post_time - pre_time = window + 2 dt and include gravity's
 * -g (post_time - pre_time) in dVz: that span is the dt to give the impact model for them. */
typedef struct rs_measured_impact {
    rs_impact_window window;     /* snapped to the samples */
    double pre_time, post_time;  /* s */
    double peak_vertical_force;  /* max F_vertical / W in the window */
    double peak_ground_force;    /* F_ground / W of largest magnitude in the window (signed) */
    rs_roll_plane_measurement before, after, change;
    bool has_energy;
    rs_measured energy_before, energy_after;   /* J */
    rs_measured energy_loss;     /* E_before - E_after, J */
    rs_measured energy_loss_fraction;          /* of E_before */
} rs_measured_impact;

/* Measures the impact in window (given or found), widened to whole samples: from the last
 * sample at or before its start to the first at or after its end. -1 with err when the window
 * reaches beyond the data or the pre- or post-impact sample is missing (the window too near the
 * ends of the data or a break in the sampling). */
int rs_measure_impact(const rs_motion_series *series, rs_impact_window window,
                      rs_measured_impact *impact, char *err, size_t errlen);

/* ---- the outcome ----------------------------------------------------------------------- */

/* How a measured motion ends: at rest (slow for rest_hold, as a run's rest); slow from some
 * sample to the end of the data but for less than rest_hold (the recording stopped with the
 * vehicle still: rest there as far as it shows); or still moving at its last sample. */
typedef enum rs_motion_end { RS_MOTION_REST, RS_MOTION_SLOW_AT_END, RS_MOTION_MOVING_AT_END }
    rs_motion_end;

/* A measured rollover's outcome, counted as a simulated run's is (docs/sequence.md,
 * "Counting", with sim/rollover.h's rs_rest_step, rs_quarter_turns, rs_rest_orientation_of and
 * rs_average_deceleration*). What a camera cannot see it takes from the analysis:
 * - trip: the first measured impact (a run's first ground contact): its window's start is the
 *   trip time and place, its pre-impact estimate (one step before) the trip speed, the CG's
 *   horizontal speed just before; no impact: not tripped (duration, distance, speed 0);
 * - rest: the first sample from which the CG speed sqrt(v_xy^2 + v_z^2) stays under
 *   rest_speed and the rate, the norm of the roll, pitch and yaw rates, under rest_rate for
 *   rest_hold (else as rs_motion_end says);
 * - peak roll rate: the largest |roll rate| from the trip on.
 * Times are from the first sample (a run's release). */
typedef struct rs_motion_outcome {
    bool tripped;
    rs_motion_end end;
    int trip_sample, rest_sample;      /* the samples at the trip and at rest */
    double trip_time, trip_speed;      /* s, m/s */
    double rest_time, duration;        /* s: first sample to rest, trip to rest */
    double roll_distance, travel_distance;          /* m: trip to rest, first sample to rest */
    double average_deceleration, average_deceleration_distance;   /* m/s^2 */
    double peak_roll_rate;             /* rad/s */
    double total_roll;                 /* the roll at rest, rad (unwrapped) */
    int quarter_turns;
    rs_rest_orientation rest_orientation;
} rs_motion_outcome;

/* first_impact: the first of rs_measure_impact's impacts, or NULL when none was measured;
 * settings: rest_speed, rest_rate and rest_hold (a run's, or rs_default_sim_settings'). */
void rs_motion_outcome_of(const rs_pose_sample *samples, const rs_motion_series *series,
                          const rs_measured_impact *first_impact, const rs_sim_settings *settings,
                          rs_motion_outcome *outcome);

/* ---- comparison with a simulation ------------------------------------------------------ */

/* A simulated impact as rollsim's impacts.csv logs it (docs/model.md section 1). */
typedef struct rs_simulated_impact {
    double time;                 /* first touch, s */
    double duration;             /* dt, s */
    rs_roll_plane_velocity before, change;
    double energy_loss;          /* eq. (5), J */
} rs_simulated_impact;

/* The simulated impact whose [time, time + duration] overlaps the measured window most; -1 if
 * none overlaps. */
int rs_match_simulated_impact(const rs_measured_impact *measured,
                              const rs_simulated_impact *simulated, int count);

/* The simulation referred to the measurement's pre- and post-impact times by free flight, so
 * that the two differ only by the impact: the vertical velocity before moves by
 * -g (pre_time - time) and dVz by -g ((post_time - pre_time) - duration); v_y, w, dVy, dw and
 * dE are taken as they are. z = (simulated - measured) / measurement uncertainty (NAN when that
 * is 0). */
typedef struct rs_impact_comparison {
    rs_roll_plane_velocity before, change;   /* the simulation, referred */
    double energy_loss;
    rs_roll_plane_velocity before_z, change_z;
    double energy_loss_z;
} rs_impact_comparison;

void rs_compare_impact(const rs_measured_impact *measured, const rs_simulated_impact *simulated,
                       double gravity, rs_impact_comparison *comparison);

#endif
