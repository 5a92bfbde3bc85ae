# SAE J2114 dolly rollover of the Ford SUV of SAE 2008-01-0178: driver's side leading, 31 mph.
# The default scenario: `rollsim run configs/scenarios/j2114-ford-suv.yaml`.
# Any value can be overridden: --set launch.speed=30mph --set vehicle.template.track=1.55m
#   --set vehicle.parts.roof.restitution=0.1 --set ground.surface=grass

name: SAE J2114 dolly rollover, Ford SUV (SAE 2008-01-0178), driver's side leading, 31 mph
type: dolly
vehicle: ../vehicles/ford-explorer-1998.yaml

launch:                      # SAE J2114 and docs/launch.md
  speed: 31 mph              # test speed of this scenario (the paper's first impact: 29.5 mph)
  platform_angle: 23 deg     # J2114
  flange_height: 9 in        # J2114: flange top above the ground (the 4 in flange's top)
  deceleration: 20 g         # J2114: at least 20 g for at least 40 ms
  trip_friction: 0.8         # tire friction of the trip (docs/launch.md); calibrated so the
                             # release roll rate is near the paper's -62 deg/s at impact 1
  leading_side: driver

ground:
  surface: concrete          # SAE J2114: a level concrete surface, skid number about 75 at 40 mph
                             # (docs/model.md section 3); concrete's contact scales are asphalt's

settings:                    # the model settings (docs/sequence.md); these are the defaults
  flight_step: 5 ms
  contact_step: 10 ms
  touchdown_tolerance: 0.01 ms
  pose_rule: delayed         # the impact geometry of the pose a quarter of dt after first touch
  pose_fraction: 0.25        # (calibrated: docs/validation.md)
  point_rule: pressure       # the contact point at the centre of pressure of the penetration
  impulse: spread            # the impulse acts at a constant rate over the impact duration dt
                             # (phased, instant, literal: docs/sequence.md)
  impact_roll_span: 40 deg   # an impact lasts at most the time to roll 40 deg (the paper's: 19-32)
  rebound_speed: 1 m/s       # the contact point leaves at most this fast (elastic limit)
  impact_speed_ratio: 1.0    # an impact when (1+e)|v_zc| >= 1.0 g dt and |v_zc| >= 0.3 m/s;
  sustained_contact_speed: 0.3 m/s   # slower touchdowns are sustained contact (docs/sequence.md)
  friction_cone: coulomb     # each sliding contact point's friction at mu N (ode: as ODE's LCP
                             # shares it, up to several times mu N on a lightly loaded point;
                             # docs/sequence.md)
  contact_solver: rollsim    # what steps sustained contact: rollsim's own step for the one body,
                             # Coulomb's law exact at every point in one solve (ode: ODE's
                             # dWorldStep, with friction_cone above; docs/sequence.md)
  free_rolling_wheels: false # the test vehicle's wheels are taken as locked (in park): they
                             # slide at the tire friction any way (true: they roll freely)
  max_time: 30 s
  max_impacts: 200
