# A midsize sedan: the 1998 Chevrolet Lumina of NHTSA's light vehicle inertial parameter database.
#
# Sources: "NHTSA" = the 1998 Chevrolet Lumina row of SAE 1999-01-1336 (Heydinger et al.;
# shared/data/vehicles-nhtsa-inertia.csv); "spec" = published specifications of the 1995-1999
# Lumina sedan. "estimate" marks a number nobody measured for this vehicle: change it when you
# have a measurement. Lengths may carry units (m, cm, mm, in, ft); a bare number is SI.
#
# Frame: x forward, y left, z up, origin at the CG.

name: 1998 Chevrolet Lumina
mass: 1583 kg                    # NHTSA: measured mass
# The inertia tensor about the CG, bare numbers in kg m^2 (there is no unit for them). ixy, ixz,
# iyz are the tensor's off-diagonal elements (ixz = I[0][2] = -integral of x z dm in this frame).
inertia:
  ixx: 588                       # NHTSA: roll
  iyy: 2699                      # NHTSA: pitch
  izz: 2952                      # NHTSA: yaw
  ixy: 0                         # left-right symmetry
  ixz: 92                        # NHTSA: roll-yaw product. The data file does not state its sign
                                 # convention; NHTSA measures in SAE axes (y right, z down), where
                                 # a product integral of x z dm = 92 is the tensor element +92 in
                                 # this frame. Either sign tilts the principal axis only 2.2 deg.
  iyz: 0                         # left-right symmetry
cg_height: 0.561 m               # NHTSA: CG height
cg_behind_front_axle: 40.85 in   # estimate: 0.38 x wheelbase, a typical 62/38 front/rear split
                                 # of a front-drive sedan

template:
  track: 1.506 m                 # NHTSA: track width
  wheelbase: 107.5 in            # spec
  tire_radius: 0.33 m            # spec tires P225/60R16: 0.338 m unloaded; about 0.33 m
                                 # loaded (estimate of the deflection)
  tire_width: 0.225 m            # spec: P225 section width
  overall_length: 200.9 in       # spec: about 200.9 in
  overall_width: 72.5 in         # spec: about 72.5 in
  overall_height: 55.2 in        # spec: about 55.2 in
  ground_clearance: 0.14 m       # estimate: about 5.5 in, typical of a midsize sedan (under the floor)
  rocker_height: 0.20 m          # estimate: the sills' lower edge, above the lowest point; below it the
                                 # body's sides come in to the tires' outer faces, so a 6 in curb
                                 # meets the tires first (0: a box down to ground_clearance)
  beltline_height: 0.93 m        # estimate: bottom of the side glass
  roof_width: 1.30 m             # estimate: roof panel across the rails
  roof_length: 1.55 m            # estimate: windshield header to the top of the back glass
  roof_rail_radius: 0.08 m       # estimate: rounding of the roof's side edges
  front_overhang: 1.00 m         # estimate: of the 93.4 in of overhang (length less wheelbase)
  hood_height: 0.90 m            # estimate: below the beltline, so no separate hood part

# With this roof the template leaves a rear deck behind the back glass (a sedan). Its parts are
# wheel_fl, wheel_fr, wheel_rl, wheel_rr, body, greenhouse and roof (no separate hood or trunk
# part: both lie below the beltline, on the body). Override contact parameters per kind or part:
#   contact: {wheel: {friction: 0.5}}
#   parts: {roof: {restitution: 0.05}}
