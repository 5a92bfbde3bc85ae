# The default J2114 rollover over launch speed and the trip's tire friction (a heat map with
# 'rollsim plot'): the two inputs the outcome is most sensitive to (docs/validation.md).
scenario: ../scenarios/j2114-ford-suv.yaml
vary:
  launch.speed: 28 mph:33 mph:6
  launch.trip_friction: [0.6, 0.7, 0.8, 0.9, 1.0]
