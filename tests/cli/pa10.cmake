# kpo pa10 fk Q1..Q7 / kpo pa10 ik --position X Y Z --rotation R11..R33 [--seed Q1..Q7]
# (docs/cli.md). Joint angles in degrees unless --radians.
kpo_cli_test(NAME pa10.fk.zero EXIT 0
  STDOUT "^position 0 0 1\\.317\nrotation\n  1 0 0\n  0 1 0\n  0 0 1\n$"
  ARGS pa10 fk 0 0 0 0 0 0 0)
kpo_cli_test(NAME pa10.fk.shoulder_pitch.json EXIT 0
  STDOUT "^\\{\"position\":\\[1\\.0,0\\.0,0\\.317[0-9]*\\],\"rotation\":\\[\\[0\\.0,0\\.0,1\\.0\\],\\[0\\.0,1\\.0,0\\.0\\],\\[-1\\.0,0\\.0,0\\.0\\]\\]\\}\n$"
  ARGS pa10 fk 0 90 0 0 0 0 0 --json)
kpo_cli_test(NAME pa10.fk.elbow EXIT 0 STDOUT "^position 0\\.55 0 0\\.767\n"
  ARGS pa10 fk 0 0 0 90 0 0 0)
kpo_cli_test(NAME pa10.fk.radians EXIT 0 STDOUT "^position 1 0 0\\.317\n"
  ARGS pa10 fk 0 1.5707963267948966 0 0 0 0 0 --radians)
kpo_cli_test(NAME pa10.fk.simulator EXIT 0 STDOUT "^position 0 0 1\\.345\n"
  ARGS pa10 fk 0 0 0 0 0 0 0 --model simulator)
kpo_cli_test(NAME pa10.fk.general EXIT 0
  STDOUT "^position 0\\.50543715 0\\.31318659 0\\.98809339\nrotation\n  -0\\.86495334 0\\.48302808 0\\.13616018\n"
  ARGS pa10 fk 10 20 30 40 50 60 70)

# FK of (10, 20, 30, 40, 50, 60, 70)° at full precision, solved back from that seed.
set(_pos 0.5054371517304325 0.31318659042535785 0.9880933854464572)
set(_rot -0.8649533374155041 0.4830280821274138 0.13616018496643345
         0.1599719286757129 0.008211218396331564 0.9870874114931365
         0.4756728982499988 0.8755663582897415 -0.08437325465860758)
kpo_cli_test(NAME pa10.ik.seeded EXIT 0
  STDOUT "^q 10 20 30 40 50 60 70\narm_angle [-0-9.]+\nbranch shoulder\\+ elbow\\+ wrist\\+\nmargin 0\\.[0-9]+\n$"
  ARGS pa10 ik --position ${_pos} --rotation ${_rot} --seed 10 20 30 40 50 60 70)
kpo_cli_test(NAME pa10.ik.seeded.json EXIT 0
  STDOUT "^\\{\"q\":\\[(10\\.0|9\\.9999)[0-9]*,(20\\.0|19\\.9999)[0-9]*,(30\\.0|29\\.9999)[0-9]*,(40\\.0|39\\.9999)[0-9]*,(50\\.0|49\\.9999)[0-9]*,(60\\.0|59\\.9999)[0-9]*,(70\\.0|69\\.9999)[0-9]*\\]\\}\n$"
  ARGS pa10 ik --json --position ${_pos} --rotation ${_rot} --seed 10 20 30 40 50 60 70)
kpo_cli_test(NAME pa10.ik.max_margin EXIT 0
  STDOUT "^q -?[0-9.]+ -?[0-9.]+ -?[0-9.]+ -?[0-9.]+ -?[0-9.]+ -?[0-9.]+ -?[0-9.]+\narm_angle"
  ARGS pa10 ik --position ${_pos} --rotation ${_rot})
kpo_cli_test(NAME pa10.ik.typed_rotation EXIT 0 STDOUT "^q -?[0-9.]+ -?[0-9.]+ -?[0-9.]+ -?[0-9.]+ -?[0-9.]+ -?[0-9.]+ -?[0-9.]+\n"
  ARGS pa10 ik --position 0.5 0.2 0.1 --rotation 0.7071 0.7071 0 0.7071 -0.7071 0 0 0 -1)
kpo_cli_test(NAME pa10.ik.radians.json EXIT 0 STDOUT "^\\{\"q\":\\[(-?[0-9.e]+,)+-?[0-9.e]+\\]\\}\n$"
  ARGS pa10 ik --position 0.5 0.2 0.1 --rotation 1 0 0 0 -1 0 0 0 -1 --radians --json)
kpo_cli_test(NAME pa10.ik.unreachable EXIT 1 STDOUT "^unreachable\n$"
  ARGS pa10 ik --position 2 0 0 --rotation 1 0 0 0 1 0 0 0 1)
kpo_cli_test(NAME pa10.ik.unreachable.json EXIT 1
  STDOUT "^\\{\"q\":null,\"status\":\"unreachable\"\\}\n$"
  ARGS pa10 ik --position 2 0 0 --rotation 1 0 0 0 1 0 0 0 1 --json)
kpo_cli_test(NAME pa10.ik.joint_limits EXIT 1 STDOUT "^joint_limits\n$"
  ARGS pa10 ik --position 0.2 0 0.387 --rotation 1 0 0 0 1 0 0 0 1 --seed 0 20 0 60 0 40 0)
kpo_cli_test(NAME pa10.ik.singular EXIT 1 STDOUT "^singular\n$"
  ARGS pa10 ik --position 0 0 1.317 --rotation 1 0 0 0 1 0 0 0 1)

# bad input: exit 2, message on stderr, nothing on stdout
kpo_cli_test(NAME pa10.fk.count EXIT 2 STDERR "7 joint values" ARGS pa10 fk 1 2 3)
kpo_cli_test(NAME pa10.fk.nan EXIT 2 STDERR "joint 3: 'nan' is not a finite number"
  ARGS pa10 fk 0 0 nan 0 0 0 0)
kpo_cli_test(NAME pa10.fk.limit EXIT 2 STDERR "joint 2 = 100° is outside"
  ARGS pa10 fk 0 100 0 0 0 0 0)
kpo_cli_test(NAME pa10.fk.not_a_number EXIT 2 STDERR "joint 4" ARGS pa10 fk 0 0 0 x 0 0 0)
kpo_cli_test(NAME pa10.ik.not_rotation EXIT 2 STDERR "not a rotation"
  ARGS pa10 ik --position 0.5 0 0.3 --rotation 1 0 0 0 1 0 0 0 2)
kpo_cli_test(NAME pa10.ik.reflection EXIT 2 STDERR "det < 0"
  ARGS pa10 ik --position 0.5 0 0.3 --rotation 1 0 0 0 1 0 0 0 -1)
kpo_cli_test(NAME pa10.ik.no_rotation EXIT 2 STDERR "--rotation" ARGS pa10 ik --position 0.5 0 0.3)
kpo_cli_test(NAME pa10.ik.short_position EXIT 2 STDERR "--position needs 3 numbers"
  ARGS pa10 ik --position 0.5 0)
kpo_cli_test(NAME pa10.ik.nan_position EXIT 2 STDERR "position value 2"
  ARGS pa10 ik --position 0.5 nan 0.3 --rotation 1 0 0 0 1 0 0 0 1)
kpo_cli_test(NAME pa10.ik.nan_seed EXIT 2 STDERR "joint 6"
  ARGS pa10 ik --position 0.5 0 0.3 --rotation 1 0 0 0 -1 0 0 0 -1 --seed 0 0 0 0 0 nan 0)
kpo_cli_test(NAME pa10.unknown EXIT 2 STDERR "fk' or 'ik'" ARGS pa10 jacobian)
kpo_cli_test(NAME pa10.bad_model EXIT 2 STDERR "--model" ARGS pa10 fk 0 0 0 0 0 0 0 --model puma)
kpo_cli_test(NAME pa10.unknown_option EXIT 2 STDERR "unknown option"
  ARGS pa10 fk 0 0 0 0 0 0 0 --fast)

# Infinity is not a joint value either (docs/limits.md).
kpo_cli_test(NAME pa10.fk.inf EXIT 2 STDERR "'-inf' is not a finite number"
  ARGS pa10 fk 0 0 0 0 0 0 -inf)
