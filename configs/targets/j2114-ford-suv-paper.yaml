# Calibration targets: the SAE 2008-01-0178 J2114 test of the Ford SUV, as measured.
# Impacts 1 and 2 are the paper's video analysis (tests/data/impacts-2008-01-0178.csv, rows 1 and
# 2: pre-impact velocities and changes with their uncertainties). The average deceleration is the
# middle of the 0.35-0.6 g published for dolly rollovers (docs/validation.md), with its spread as
# the uncertainty. Run:
#   rollsim calibrate configs/scenarios/j2114-ford-suv.yaml --targets configs/targets/j2114-ford-suv-paper.yaml \
#       --free launch.trip_friction=0.6:1.0 --free settings.pose_fraction=0:0.5 \
#       --free vehicle.contact.roof.friction=0.1:0.3
# (The rows of the CSV alone: --targets tests/data/impacts-2008-01-0178.csv.)
average_deceleration: {value: 0.45 g, uncertainty: 0.08 g}
impacts:
  - {impact: 1,
     vy: {value: 29.5 mph, uncertainty: 0.7 mph}, vz: {value: -3.4 mph, uncertainty: 0.7 mph},
     w: {value: -62 deg/s, uncertainty: 18 deg/s},
     dvy: {value: -4.9 mph, uncertainty: 1.0 mph}, dvz: {value: 6.7 mph, uncertainty: 1.0 mph},
     dw: {value: -163 deg/s, uncertainty: 25 deg/s}}
  - {impact: 2,
     vy: {value: 24.0 mph, uncertainty: 0.7 mph}, vz: {value: -2.3 mph, uncertainty: 0.7 mph},
     w: {value: -225 deg/s, uncertainty: 18 deg/s},
     dvy: {value: -1.1 mph, uncertainty: 1.0 mph}, dvz: {value: 3.2 mph, uncertainty: 1.0 mph},
     dw: {value: 60 deg/s, uncertainty: 25 deg/s}}
