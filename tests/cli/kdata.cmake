# kpo kdata (docs/cli.md, docs/vision.md). The frames in tests/data/kdata/ were written by
#   example_21_vision_pipeline --test-data tests/data/kdata
# (a 240×180 rendering of a rope with two crossings, σ = 1 mm height noise and missing depth;
# its table alone; its exact mask; two separate ropes; the ground truth from both ends).
# (Keep the [ and ] of each regex balanced: CMake lists do not split inside brackets.)
set(_kd "@DATA@/kdata")
set(_frame --rgb ${_kd}/rope_rgb.png --height ${_kd}/rope_height.png --camera ${_kd}/camera.json)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/data/kdata/rope_ends.txt _kd_ends)
list(GET _kd_ends 1 _kd_end)
set(_truth "1 2 3 4\n2 1 4 3\n1 2 1 2\n$")
set(_reversed "1 2 3 4\n2 1 4 3\n2 1 2 1\n$")

kpo_cli_test(NAME kdata.text EXIT 0
  STDOUT "^# K-data: 4 passages \\(2 crossings\\), rope width [0-9.]+ px.*# 0 start .*# 5 end .*${_truth}"
  ARGS kdata ${_frame})
kpo_cli_test(NAME kdata.json EXIT 0
  STDOUT "^\\{\"kdata\":\\{\"points\":\\[\\{\"kind\":\"start\".*\\],\"segments\":\\[\\{\"chain\":.*\\]\\},\"pdata\":\\{\"sigma\":\\[2,1,4,3\\],\"attr\":\\[1,2,1,2\\]\\}\\}\n$"
  ARGS kdata ${_frame} --json)
kpo_cli_test(NAME kdata.background_rgb EXIT 0 STDOUT "${_truth}"
  ARGS kdata ${_frame} --background ${_kd}/table_rgb.png)
kpo_cli_test(NAME kdata.background_rgb_height EXIT 0 STDOUT "${_truth}"
  ARGS kdata ${_frame} --background ${_kd}/table_rgb.png:${_kd}/table_height.png)
kpo_cli_test(NAME kdata.mask EXIT 0 STDOUT "${_truth}"
  ARGS kdata ${_frame} --mask ${_kd}/rope_mask.png)
kpo_cli_test(NAME kdata.start_at_the_other_end EXIT 0 STDOUT "${_reversed}"
  ARGS kdata ${_frame} --start ${_kd_end})
kpo_cli_test(NAME kdata.debug EXIT 0 STDOUT "${_truth}"
  ARGS kdata ${_frame} --debug kdata_debug)
set_tests_properties(cli.kdata.debug PROPERTIES FIXTURES_SETUP kdata_debug)
add_test(NAME cli.kdata.debug_pictures
  COMMAND ${CMAKE_COMMAND} -E cat kdata_debug/frame.png kdata_debug/mask.png
          kdata_debug/skeleton.png kdata_debug/graph.png kdata_debug/trace.png
          kdata_debug/kdata.svg kdata_debug/stages.json
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cli.kdata.debug_pictures PROPERTIES FIXTURES_REQUIRED kdata_debug
                     LABELS cli)

kpo_cli_test(NAME kdata.two_ropes EXIT 2
  STDERR "more than one rope: separate blobs at pixels \\([0-9]+, [0-9]+\\)"
  ARGS kdata --rgb ${_kd}/two_ropes_rgb.png --height ${_kd}/two_ropes_height.png
       --camera ${_kd}/camera.json)
kpo_cli_test(NAME kdata.two_ropes_debug EXIT 2 STDERR "more than one rope"
  ARGS kdata --rgb ${_kd}/two_ropes_rgb.png --height ${_kd}/two_ropes_height.png
       --camera ${_kd}/camera.json --debug kdata_debug_two)
kpo_cli_test(NAME kdata.no_rope EXIT 2 STDERR "no rope"
  ARGS kdata --rgb ${_kd}/table_rgb.png --height ${_kd}/table_height.png
       --camera ${_kd}/camera.json)
kpo_cli_test(NAME kdata.missing_camera EXIT 2 STDERR "--camera is required"
  ARGS kdata --rgb ${_kd}/rope_rgb.png --height ${_kd}/rope_height.png)
kpo_cli_test(NAME kdata.bad_start EXIT 2 STDERR "--start: '1\\.5' is not X,Y"
  ARGS kdata ${_frame} --start 1.5)
kpo_cli_test(NAME kdata.missing_file EXIT 2 STDERR "no_such.png"
  ARGS kdata --rgb ${_kd}/no_such.png --height ${_kd}/rope_height.png
       --camera ${_kd}/camera.json)
kpo_cli_test(NAME kdata.unknown_option EXIT 2 STDERR "unknown option '--colour'"
  ARGS kdata ${_frame} --colour red)

# Limits and the findings of the first fuzzing run (docs/limits.md).
kpo_cli_test(NAME kdata.start_nan EXIT 2 STDERR "--start X: 'nan' is not a finite number"
  ARGS kdata ${_frame} --start nan,nan)
kpo_cli_test(NAME kdata.start_inf EXIT 2 STDERR "--start X: 'inf' is not a finite number"
  ARGS kdata ${_frame} --start inf,inf)
kpo_cli_test(NAME kdata.png_bomb EXIT 2
  STDERR "bomb_1e6.png': its header claims 1000000x1000000 pixels .*limit of 67108864 pixels"
  ARGS kdata --rgb ${_kd}/bomb_1e6.png --height ${_kd}/rope_height.png --camera ${_kd}/camera.json)
kpo_cli_test(NAME kdata.camera_directory EXIT 2 STDERR "kdata': read error \\(Is a directory\\)"
  ARGS kdata --rgb ${_kd}/rope_rgb.png --height ${_kd}/rope_height.png --camera ${_kd})
kpo_cli_test(NAME kdata.camera_out_of_range EXIT 2
  STDERR "camera_tiny.json': camera: meters_per_pixel 4.94[0-9]*e-324 is outside the physical range"
  ARGS kdata --rgb ${_kd}/rope_rgb.png --height ${_kd}/rope_height.png
       --camera ${_kd}/camera_tiny.json)
