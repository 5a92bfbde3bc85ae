# The default J2114 rollover over the launch speed: where the quarter-turn count changes.
# Run: build/rollsim sweep configs/sweeps/j2114-speed.yaml --out speed.csv
#      build/rollsim plot speed.csv
scenario: ../scenarios/j2114-ford-suv.yaml
vary:
  launch.speed: 27 mph:33 mph:13
