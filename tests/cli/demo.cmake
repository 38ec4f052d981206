# kpo demo [--knot NAME] [--seed S] [--out DIR] [--json] (docs/cli.md, docs/closed-loop.md):
# bad command lines are exit 2 with the problem named, before anything is simulated. The full
# run (a tied overhand seen through the camera) is the closed-loop test of tests/mujoco/.
if(TARGET kpo::mujoco)
  kpo_cli_test(NAME demo.unknown_knot EXIT 2
    STDERR "no bundled demonstration 'granny' \\(known: overhand, figure-eight, tucked-overhand, cinquefoil, stevedore\\)"
    ARGS demo --knot granny)
  kpo_cli_test(NAME demo.bad_seed EXIT 2 STDERR "--seed: '-3' is not a non-negative integer"
    ARGS demo --seed -3)
  kpo_cli_test(NAME demo.seed_not_number EXIT 2 STDERR "--seed: '7x' is not a non-negative integer"
    ARGS demo --seed 7x)
  kpo_cli_test(NAME demo.unknown_option EXIT 2 STDERR "unknown option '--fast'" ARGS demo --fast)
  kpo_cli_test(NAME demo.missing_value EXIT 2 STDERR "--out needs a value" ARGS demo --out)
  kpo_cli_test(NAME demo.extra_argument EXIT 2 STDERR "unexpected argument 'overhand'"
    ARGS demo overhand)
else()
  kpo_cli_test(NAME demo.no_mujoco EXIT 2 STDERR "kpo demo needs the simulated world" ARGS demo)
endif()
