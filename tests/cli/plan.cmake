# kpo plan --camera F [--start X,Y] FRAME... [--svg FILE] [--json] (docs/cli.md). The frames are
# the bundled overhand demonstration, rendered at test time by examples/30_demonstrations.cpp
# into ${CMAKE_CURRENT_BINARY_DIR}/plan_frames (fixture kpo_plan_frames).
set(_pf ${CMAKE_CURRENT_BINARY_DIR}/plan_frames)
file(MAKE_DIRECTORY ${_pf})
add_test(NAME cli.plan.frames COMMAND example_30_demonstrations overhand WORKING_DIRECTORY ${_pf})
set_tests_properties(cli.plan.frames PROPERTIES FIXTURES_SETUP kpo_plan_frames LABELS cli)
set(_f0 ${_pf}/overhand_0_rgb.png:${_pf}/overhand_0_height.png)
set(_f1 ${_pf}/overhand_1_rgb.png:${_pf}/overhand_1_height.png)
set(_f2 ${_pf}/overhand_2_rgb.png:${_pf}/overhand_2_height.png)
set(_f3 ${_pf}/overhand_3_rgb.png:${_pf}/overhand_3_height.png)
set(_cam ${_pf}/camera.json)

kpo_cli_test(NAME plan.overhand.text EXIT 0
  STDOUT "state 1 \\(frame 0\\): 0 crossing\\(s\\)\nstep 1: R1 s=1 first=lower sign=\\+  \\(also Cs s=1 terminal=under sign=\\+, Ce s=1 terminal=over sign=\\+\\)\n  cross: terminal=end segment=1 position=0\\.[0-9]+ direction=over argument=-9[0-9]\\.[0-9] length=0\\.[0-9]+\n.*step 2: Ce s=2 terminal=under sign=\\+\n  cross: terminal=end segment=2 .*direction=under.*step 3: Ce s=3 terminal=over sign=\\+\n.*state 4 \\(frame 3\\): 3 crossing\\(s\\).*knot: 3_1 \\(over-closure: jones t \\+ t\\^3 - t\\^4\\)\n$"
  ARGS plan --camera ${_cam} ${_f0} ${_f1} ${_f2} ${_f3})
kpo_cli_test(NAME plan.overhand.json EXIT 0
  STDOUT "\"moves\":.\"R1 s=1 first=lower sign=.\",\"Cs s=1 terminal=under sign=.\",\"Ce s=1 terminal=over sign=.\".,\"cross\":.\"terminal\":\"end\",\"segment\":1,.*\"knot\":.\"name\":\"3_1\",\"mirror\":false"
  ARGS plan --camera ${_cam} ${_f0} ${_f1} ${_f2} ${_f3} --json)
kpo_cli_test(NAME plan.overhand.svg EXIT 0 STDOUT "knot: 3_1"
  ARGS plan --camera ${_cam} --start 0.2,-0.55 ${_f0} ${_f1} ${_f2} ${_f3}
       --svg ${CMAKE_CURRENT_BINARY_DIR}/plan_overhand.svg)
kpo_cli_test(NAME plan.repeated_frames_are_one_state EXIT 0
  STDOUT "state 2 \\(frame 2\\): 1 crossing.*state 3 \\(frame 3\\): 2 crossing"
  ARGS plan --camera ${_cam} ${_f0} ${_f1} ${_f1} ${_f2})
kpo_cli_test(NAME plan.jump_is_unexplained EXIT 1
  STDOUT "step 1: R1 s=1.*step 2: unexplained \\(frames 1 -> 2: no single movement primitive.*before:\n1 2\n2 1\n4 3\n  after:\n1 2 3 4 5 6\n"
  ARGS plan --camera ${_cam} ${_f0} ${_f1} ${_f3})
kpo_cli_test(NAME plan.jump_is_unexplained.json EXIT 1
  STDOUT "\"unexplained\":\\{\"step\":2,\"frames\":\\[1,2\\],\"before\":\\{\"sigma\":\\[2,1\\]"
  ARGS plan --camera ${_cam} ${_f0} ${_f1} ${_f3} --json)
kpo_cli_test(NAME plan.no_camera EXIT 2 STDERR "--camera is required"
  ARGS plan ${_f0})
kpo_cli_test(NAME plan.no_frames EXIT 2 STDERR "no FRAME given"
  ARGS plan --camera ${_cam})
kpo_cli_test(NAME plan.bad_frame_argument EXIT 2 STDERR "frame 0: 'overhand.png' is not rgb.png:height.png"
  ARGS plan --camera ${_cam} overhand.png)
kpo_cli_test(NAME plan.missing_png EXIT 2 STDERR "frame 1: "
  ARGS plan --camera ${_cam} ${_f0} ${_pf}/none_rgb.png:${_pf}/none_height.png)
kpo_cli_test(NAME plan.bad_start EXIT 2 STDERR "--start: 'x' is not X,Y"
  ARGS plan --camera ${_cam} --start x ${_f0})
set_tests_properties(cli.plan.overhand.text cli.plan.overhand.json cli.plan.overhand.svg
  cli.plan.repeated_frames_are_one_state cli.plan.jump_is_unexplained
  cli.plan.jump_is_unexplained.json cli.plan.no_camera cli.plan.no_frames
  cli.plan.bad_frame_argument cli.plan.missing_png cli.plan.bad_start
  PROPERTIES FIXTURES_REQUIRED kpo_plan_frames)

# --start must be finite (docs/limits.md); it is checked before any frame is read.
kpo_cli_test(NAME plan.start_nan EXIT 2 STDERR "--start Y: 'nan' is not a finite number"
  ARGS plan --camera @DATA@/kdata/camera.json --start 0.1,nan a.png:b.png c.png:d.png)
