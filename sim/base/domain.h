/* The input domain: the documented bounds every value of a scenario, a vehicle, a ground and the
 * command line is checked against before a run (docs/reliability.md, "Input domains, limits and
 * fuzzing"). A value outside them is refused with an error that names the file, the key and the
 * range; nothing outside them ever reaches ODE or libccd. SI units. */
#ifndef ROLLSIM_SIM_BASE_DOMAIN_H
#define ROLLSIM_SIM_BASE_DOMAIN_H

/* Vehicle. */
#define RS_MIN_VEHICLE_MASS 1.0          /* kg */
#define RS_MAX_VEHICLE_MASS 1.0e5        /* kg: a loaded truck is 4e4 */
#define RS_MIN_GYRATION 0.01             /* m: radius of gyration */
#define RS_MAX_GYRATION 20.0             /* m */
#define RS_MAX_INERTIA 1.0e8             /* kg m^2: any tensor element */
#define RS_MAX_VEHICLE_SIZE 30.0         /* m: any dimension, part size or part position */
#define RS_MAX_CONTACT_DURATION 10.0     /* s: an impact's duration */
#define RS_MAX_FRICTION 10.0             /* impulse ratio, friction and sliding friction */

/* Motion at release. */
#define RS_MAX_SPEED 100.0               /* m/s: launch speed, each velocity and its magnitude */
#define RS_MAX_BODY_RATE 100.0           /* rad/s: each body rate and the rate's magnitude */
#define RS_MAX_ANGLE 62.83185307179586   /* rad: 10 turns, any initial roll or yaw */
#define RS_MAX_DECELERATION 9806.65      /* m/s^2: 1000 g, the dolly's */
#define RS_MAX_FLANGE_HEIGHT 1.0         /* m */

/* Ground. */
#define RS_MAX_GROUND_EXTENT 1.0e4       /* m: how far any ground coordinate reaches from the origin */

/* Settings. */
#define RS_MAX_TRAJECTORY_RATE 1.0e4     /* Hz of trajectory.csv */
#define RS_MIN_REST_SPEED 1.0e-4         /* m/s: a smaller threshold may never be reached */
#define RS_MIN_REST_RATE 1.0e-4          /* rad/s */
#define RS_MAX_REST_THRESHOLD 10.0       /* m/s or rad/s */
#define RS_MAX_RUN_TIME 3600.0           /* s: settings.max_time */
#define RS_DEFAULT_MAX_STEPS 1000000     /* settings.max_steps: the default step budget */
#define RS_MAX_MAX_STEPS 100000000       /* its largest value */
#define RS_MAX_CONTACT_STIFFNESS 1.0e10  /* N/m */
#define RS_MAX_CONTACT_DAMPING 1.0e8     /* N s/m */

/* Inside a run: a state beyond these (or not finite) ends it with an error. */
#define RS_MAX_STATE_SPEED 1000.0        /* m/s */
#define RS_MAX_STATE_RATE 1000.0         /* rad/s */
#define RS_MAX_STATE_DISTANCE 1.0e5      /* m from the origin */

/* A trajectory analyze reads (tracked motion or rollsim's). */
#define RS_MAX_TRACK_TIME 1.0e5          /* s: |t| */
#define RS_MAX_TRACK_ANGLE 1.0e4         /* rad: |roll|, |pitch|, |yaw|, unwrapped: 1600 turns */

/* Inputs. */
#define RS_MAX_CONFIG_BYTES (4 * 1024 * 1024)      /* a YAML file */
#define RS_MAX_CSV_BYTES (64 * 1024 * 1024)   /* a CSV analyze, calibrate, plot, export read */
#define RS_MAX_JSON_BYTES (4 * 1024 * 1024)   /* a summary.json plot and export read */

#endif
