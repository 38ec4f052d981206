# kpo commands --plan PLAN.json --step I --present rgb.png:height.png --camera F [--svg FILE]
# [--json] (docs/cli.md, docs/manipulation.md). The bundled overhand and figure-eight
# demonstrations are rendered by examples/30_demonstrations.cpp and planned with `kpo plan`
# (fixture kpo_commands_inputs); the present frames are the same frames read through a camera
# file that lays the table's middle onto the middle of the default work area, scaled so that the
# rope is 0.8 m long (its radius and heights scaled alike): the 0.8 m rope in the work area.
set(_cf ${CMAKE_CURRENT_BINARY_DIR}/commands_frames)
file(MAKE_DIRECTORY ${_cf})
# The demonstration's 3.464 m rope to 0.8 m: s = 0.8 / 3.464; the table centre (0.7995, -0.5995)
# onto the work area centre (0.6, 0).
file(WRITE ${_cf}/workcell_camera.json
  "{\"meters_per_pixel\": 0.000230947, \"origin\": [0.415356, 0.138453], \"height_scale\": 0.0000230947}\n")
file(WRITE ${_cf}/far_camera.json
  "{\"meters_per_pixel\": 0.000230947, \"origin\": [2.415356, 0.138453], \"height_scale\": 0.0000230947}\n")
file(WRITE ${_cf}/make_plans.cmake [=[
foreach(knot overhand figure-eight)
  set(frames)
  foreach(i 0 1 2 3 4)
    if(EXISTS ${DIR}/${knot}_${i}_rgb.png)
      list(APPEND frames ${DIR}/${knot}_${i}_rgb.png:${DIR}/${knot}_${i}_height.png)
    endif()
  endforeach()
  execute_process(COMMAND ${KPO} plan --camera ${DIR}/camera.json ${frames} --json
                  OUTPUT_FILE ${DIR}/${knot}_plan.json RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "kpo plan ${knot}: exit ${rc}")
  endif()
endforeach()
]=])
add_test(NAME cli.commands.frames COMMAND example_30_demonstrations overhand figure-eight
         WORKING_DIRECTORY ${_cf})
add_test(NAME cli.commands.plans COMMAND ${CMAKE_COMMAND} -DKPO=$<TARGET_FILE:kpo> -DDIR=${_cf}
         -P ${_cf}/make_plans.cmake)
set_tests_properties(cli.commands.frames PROPERTIES FIXTURES_SETUP kpo_commands_frames LABELS cli)
set_tests_properties(cli.commands.plans PROPERTIES FIXTURES_REQUIRED kpo_commands_frames
                     FIXTURES_SETUP kpo_commands_inputs LABELS cli)

set(_cam ${_cf}/workcell_camera.json)
set(_o ${_cf}/overhand)
set(_e ${_cf}/figure-eight)
set(_commands_tests)
# Every step of both plans is executable in the default workcell (docs/manipulation.md), the
# under-crossings (overhand step 2, figure-eight steps 2 and 4) with the helper's lift and swing
# aside, both arms within limits and speeds and clear of each other.
foreach(i 1 3)
  math(EXPR _f "${i} - 1")
  kpo_cli_test(NAME commands.overhand.step${i} EXIT 0
    STDOUT "grasp G: .*cross C: .*destination D: .*1\\. (main|helper) grasp_rope x=0\\.[0-9]+ .*main release_rope\n.*main arm: [0-9]+ samples, .*within limits yes, speeds yes.*clearance: links"
    ARGS commands --plan ${_o}_plan.json --step ${i} --present ${_o}_${_f}_rgb.png:${_o}_${_f}_height.png
         --camera ${_cam})
  list(APPEND _commands_tests cli.commands.overhand.step${i})
endforeach()
foreach(i 1 2 3 4)
  math(EXPR _f "${i} - 1")
  kpo_cli_test(NAME commands.figure_eight.step${i} EXIT 0
    STDOUT "main release_rope\n.*within limits yes, speeds yes.*clearance: links"
    ARGS commands --plan ${_e}_plan.json --step ${i} --present ${_e}_${_f}_rgb.png:${_e}_${_f}_height.png
         --camera ${_cam})
  list(APPEND _commands_tests cli.commands.figure_eight.step${i})
endforeach()
# Step 2 of the overhand goes under: the helper lifts the crossed strand and carries it aside,
# the main arm drags the terminal through, the helper lays the strand back over it.
kpo_cli_test(NAME commands.overhand.under EXIT 0
  STDOUT "1\\. +helper grasp_rope .*\n2\\. +helper lift_rope dz=0\\.1000\n3\\. +helper move_rope .*\n4\\. +main grasp_rope .*main release_rope\n[0-9]+\\. +helper move_rope .*helper release_rope\n.*main arm: .*within limits yes, speeds yes.*helper arm: .*within limits yes, speeds yes.*clearance: links"
  ARGS commands --plan ${_o}_plan.json --step 2 --present ${_o}_1_rgb.png:${_o}_1_height.png --camera ${_cam})
kpo_cli_test(NAME commands.overhand.json EXIT 0
  STDOUT "^\\{\"parameters\":\\{\"grasp\":\\{\"x\":0\\.[0-9]+,\"y\":[-0-9.e]+,\"z\":[0-9.e-]+,\"theta\":[-0-9.e]+\\},\"cross\":\\{.*\"via\":\\[\\{.*\\}\\]\\},\"commands\":\\[\\{\"arm\":\"main\",\"cmd\":\"grasp_rope\",\"x\":.*\\{\"arm\":\"main\",\"cmd\":\"lift_rope\",\"dz\":0\\.1\\}.*\\{\"arm\":\"main\",\"cmd\":\"release_rope\"\\}\\]\\}\n$"
  ARGS commands --plan ${_o}_plan.json --step 1 --present ${_o}_0_rgb.png:${_o}_0_height.png --camera ${_cam} --json)
kpo_cli_test(NAME commands.overhand.svg EXIT 0 STDOUT "main release_rope"
  ARGS commands --plan ${_o}_plan.json --step 3 --present ${_o}_2_rgb.png:${_o}_2_height.png --camera ${_cam}
       --svg ${_cf}/commands_overhand_3.svg)
kpo_cli_test(NAME commands.step_out_of_range EXIT 2 STDERR "plan step 4 is not in 1\\.\\.3"
  ARGS commands --plan ${_o}_plan.json --step 4 --present ${_o}_0_rgb.png:${_o}_0_height.png --camera ${_cam})
kpo_cli_test(NAME commands.step_not_a_number EXIT 2 STDERR "--step: '1\\.5' is not a whole number"
  ARGS commands --plan ${_o}_plan.json --step 1.5 --present ${_o}_0_rgb.png:${_o}_0_height.png --camera ${_cam})
kpo_cli_test(NAME commands.wrong_present_state EXIT 2
  STDERR "the present rope \\(2 crossing\\(s\\)\\) is not in the plan's state before step 1 \\(0 crossing\\(s\\)\\)"
  ARGS commands --plan ${_o}_plan.json --step 1 --present ${_o}_2_rgb.png:${_o}_2_height.png --camera ${_cam})
kpo_cli_test(NAME commands.unreachable EXIT 1
  STDOUT "not executable: (main|helper) arm cannot reach command 1 \\(grasp_rope\\)( approach)? at \\(2\\.[0-9]+, "
  ARGS commands --plan ${_o}_plan.json --step 1 --present ${_o}_0_rgb.png:${_o}_0_height.png
       --camera ${_cf}/far_camera.json)
kpo_cli_test(NAME commands.missing_plan EXIT 2 STDERR "--plan is required"
  ARGS commands --step 1 --present ${_o}_0_rgb.png:${_o}_0_height.png --camera ${_cam})
kpo_cli_test(NAME commands.bad_present EXIT 2 STDERR "--present: 'x\\.png' is not rgb\\.png:height\\.png"
  ARGS commands --plan ${_o}_plan.json --step 1 --present x.png --camera ${_cam})
list(APPEND _commands_tests cli.commands.overhand.under cli.commands.overhand.json
  cli.commands.overhand.svg cli.commands.step_out_of_range cli.commands.step_not_a_number
  cli.commands.wrong_present_state cli.commands.unreachable cli.commands.missing_plan
  cli.commands.bad_present)
set_tests_properties(${_commands_tests} PROPERTIES FIXTURES_REQUIRED kpo_commands_inputs)
