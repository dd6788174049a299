# The calibration grid program (thesis §4.2, Fig. 4.1; §5.2.1): the robot carries the LED tool
# through a grid over its workspace, stops exactly at each node, waits for the arm to settle,
# lights the LED for the cameras, switches it off and moves on. Any robot language:
#   mimic run pipelines/calibration-grid-program.yaml --set writer.plugin=abb_rapid --set out.dir=DIR
# DIR receives the program and grid.csv (frame,x,y,z: the nodes in visiting order), the file that
# pairs each captured image with its node for pipelines/calibrate-grid.yaml.
# Default grid: the robot's workspace at 100 mm spacing (the demonstrator: 11 x 11 x 5 = 605
# nodes). --set grid.spacing_mm=50, --set grid.box_min_mm=[...] change it; --set
# grid.pulse_s=..., grid.dwell_s=..., grid.speed_mm_s=... the timing.
version: 1
resources:
  # The thesis demonstrator (§5.1); the LED of the calibration tool on digital output 1. On the
  # controller, the TCP of the tool the program selects must be the LED's centre.
  robot: {kind: robot, outputs: [led=1]}
stages:
  grid: {plugin: calibration_grid_plan, robot: robot, spacing_mm: 100}
  writer: {plugin: motoman_inform, inputs: {plan: grid.plan}, robot: robot}
  out: {plugin: program_files, inputs: {program: writer.program, grid: grid.grid}, dir: out}
