# kpo kdata with an RGB-D camera file and --depth (docs/cli.md, docs/vision.md#rgbd). The files
# in tests/data/rgbd/ were written by
#   example_24_rgbd_acceptance --test-data tests/data/rgbd
# (a 320×240 simulated RGB-D frame of a rope with two crossings, camera tilted 25° at 0.6 m,
# σ = 2 mm at 1 m, 2 % missing depth; 16-bit millimetre and float metre depth; the table alone;
# depth noise with no table); the bad_*.json camera files are rgbd_camera.json with one field
# broken.
set(_rd "@DATA@/rgbd")
set(_rgbd --rgb ${_rd}/rgbd_colour.png --depth ${_rd}/rgbd_depth.png --camera ${_rd}/rgbd_camera.json)
set(_rgbd_truth "1 2 3 4\n2 1 4 3\n3 4 2 1\n$")

kpo_cli_test(NAME rgbd.text EXIT 0
  STDOUT "^# table plane: tilt [0-9.e-]+ deg, shift [0-9.e-]+ m, RMS residual [0-9.]+ mm, [0-9]+ of [0-9]+ depth points\n# 3-D points .*# 0 [-0-9.e]+ [-0-9.e]+ [0-9.]+\n.*# K-data: 4 passages \\(2 crossings\\).*${_rgbd_truth}"
  ARGS kdata ${_rgbd})
kpo_cli_test(NAME rgbd.float_depth EXIT 0 STDOUT "${_rgbd_truth}"
  ARGS kdata --rgb ${_rd}/rgbd_colour.png --depth ${_rd}/rgbd_depth.pfm
       --camera ${_rd}/rgbd_camera_f32.json)
kpo_cli_test(NAME rgbd.json EXIT 0
  STDOUT "\"pdata\":\\{\"sigma\":\\[2,1,4,3\\],\"attr\":\\[3,4,2,1\\]\\},\"plane\":\\{\"normal\":\\[[-0-9.e,]+\\].*\"points_3d\":..[-0-9.e]+,[-0-9.e]+,[0-9.e]+."
  ARGS kdata ${_rgbd} --json)
kpo_cli_test(NAME rgbd.debug EXIT 0 STDOUT "${_rgbd_truth}"
  ARGS kdata ${_rgbd} --debug rgbd_debug)
set_tests_properties(cli.rgbd.debug PROPERTIES FIXTURES_SETUP rgbd_debug)
add_test(NAME cli.rgbd.debug_pictures
  COMMAND ${CMAKE_COMMAND} -E cat rgbd_debug/rgbd_colour.png rgbd_debug/rgbd_inliers.png
          rgbd_debug/rgbd_top_down.png rgbd_debug/rgbd_top_down_height.png
          rgbd_debug/rgbd_coverage.png rgbd_debug/rgbd.json rgbd_debug/trace.png
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cli.rgbd.debug_pictures PROPERTIES FIXTURES_REQUIRED rgbd_debug LABELS cli)

# Bad input: no table, depth of the wrong type or size, malformed camera files, options.
kpo_cli_test(NAME rgbd.no_table EXIT 2
  STDERR "rgbd_clutter_depth.png': no table: the largest plane within 20° of the camera file's table holds [0-9.]+ % of the depth points"
  ARGS kdata --rgb ${_rd}/rgbd_colour.png --depth ${_rd}/rgbd_clutter_depth.png
       --camera ${_rd}/rgbd_camera.json)
# The colour frame of the rope with the depth of the table alone: the rope is found by its
# colour, but no strand stands higher than another.
kpo_cli_test(NAME rgbd.rope_without_relief EXIT 2 STDERR "cannot tell which strand is on top at the crossing at pixel"
  ARGS kdata --rgb ${_rd}/rgbd_colour.png --depth ${_rd}/rgbd_table_depth.png
       --camera ${_rd}/rgbd_camera.json)
# Refused depth images and camera files: name, depth image, camera file, expected error (regex),
# four list entries per test (the colour image is always rgbd_colour.png; "." stands for the
# ";" in three messages, which would split a list entry).
set(_rgbd_bad
  float_depth_for_uint16_camera rgbd_depth.pfm rgbd_camera.json
    "rgbd_depth.pfm': the camera's depth format is uint16, which is read from a 16-bit grey PNG. this is not a PNG"
  png_depth_for_float_camera rgbd_depth.png rgbd_camera_f32.json
    "rgbd_depth.png': the camera's depth format is float32 \\(metres\\), read from a PFM file. this is a PNG"
  8bit_depth rgbd_colour.png rgbd_camera.json
    "rgbd_colour.png': has 8-bit samples. a uint16 depth image is a 16-bit PNG"
  depth_wrong_size rgbd_depth.png rgbd_camera_640.json
    "rgbd_depth.png': 320x240 but the camera is 640x480"
  missing_fx rgbd_depth.png bad_missing_fx.json
    "bad_missing_fx.json': RGB-D camera: field \"fx\" is missing"
  bad_rotation rgbd_depth.png bad_rotation.json
    "bad_rotation.json': pinhole camera: the pose's rotation is not a rotation"
  bad_depth_format rgbd_depth.png bad_depth_format.json
    "bad_depth_format.json': RGB-D camera field \"depth\" field \"format\": expected \"uint16\" or \"float32\", got \"int8\""
  bad_distortion rgbd_depth.png bad_distortion.json
    "bad_distortion.json': RGB-D camera field \"distortion\": expected an array of 0, 4 or 5 numbers"
  bad_model rgbd_depth.png bad_model.json
    "bad_model.json': camera: field \"model\": expected \"pinhole\"")
list(LENGTH _rgbd_bad _n)
math(EXPR _last "${_n} - 1")
foreach(_i RANGE 0 ${_last} 4)
  math(EXPR _j1 "${_i} + 1")
  math(EXPR _j2 "${_i} + 2")
  math(EXPR _j3 "${_i} + 3")
  list(GET _rgbd_bad ${_i} _name)
  list(GET _rgbd_bad ${_j1} _depth)
  list(GET _rgbd_bad ${_j2} _cam)
  list(GET _rgbd_bad ${_j3} _err)
  kpo_cli_test(NAME rgbd.${_name} EXIT 2 STDERR "${_err}"
    ARGS kdata --rgb ${_rd}/rgbd_colour.png --depth ${_rd}/${_depth} --camera ${_rd}/${_cam})
endforeach()
kpo_cli_test(NAME rgbd.height_with_rgbd_camera EXIT 2 STDERR "--depth is required with an RGB-D camera file"
  ARGS kdata --rgb ${_rd}/rgbd_colour.png --height ${_rd}/rgbd_depth.png
       --camera ${_rd}/rgbd_camera.json)
kpo_cli_test(NAME rgbd.depth_with_topdown_camera EXIT 2 STDERR "--depth needs an RGB-D camera file"
  ARGS kdata --rgb ${_rd}/rgbd_colour.png --depth ${_rd}/rgbd_depth.png
       --camera @DATA@/kdata/camera.json)
kpo_cli_test(NAME rgbd.height_and_depth EXIT 2 STDERR "give --height or --depth, not both"
  ARGS kdata ${_rgbd} --height ${_rd}/rgbd_depth.png)
