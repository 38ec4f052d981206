# kpo apply / kpo identify (docs/cli.md). Data: tests/data/pdata/.
set(_fig "@DATA@/pdata/fig3_3.pdata")
set(_ce2 "@DATA@/pdata/fig3_3_ce2.pdata")

# --- apply ------------------------------------------------------------------------------------
kpo_cli_test(NAME apply.fig3_3_ce2 EXIT 0
  STDOUT "^1 2 3 4 5 6 7 8\n5 8 6 7 1 3 4 2\n3 4 1 2 4 2 1 3\n$"
  ARGS apply ${_fig} "Ce s=2 terminal=over sign=+")
kpo_cli_test(NAME apply.tokens_split_over_arguments EXIT 0
  STDOUT "^1 2 3 4 5 6 7 8\n5 8 6 7 1 3 4 2\n3 4 1 2 4 2 1 3\n$"
  ARGS apply ${_fig} Ce s=2 terminal=over sign=+)
kpo_cli_test(NAME apply.several_moves EXIT 0
  STDOUT "^1 2 3 4 5 6 7 8 9 10\n2 1 7 10 8 9 3 5 6 4\n3 4 3 4 1 2 4 2 1 3\n$"
  ARGS apply ${_fig} "Ce s=2 terminal=over sign=+" Cs s=1 terminal=over sign=+)
kpo_cli_test(NAME apply.no_moves_prints_the_state EXIT 0
  STDOUT "^1 2 3 4 5 6\n4 5 6 1 2 3\n3 1 2 4 2 1\n$" ARGS apply ${_fig})
kpo_cli_test(NAME apply.json EXIT 0
  STDOUT "^\\{\"sigma\":\\[2,1\\],\"attr\":\\[3,4\\]\\}\n$"
  ARGS apply @DATA@/pdata/empty.pdata "R1 s=1 first=upper sign=+" --json)
kpo_cli_test(NAME apply.stdin EXIT 0 STDIN ${_fig}
  STDOUT "^1 2 3 4 5 6\n6 3 2 5 4 1\n1 3 4 2 1 2\n$" ARGS apply - "R3 i=2 j=6 k=4")
kpo_cli_test(NAME apply.bad_move_text EXIT 2 STDERR "unknown kind 'R4'"
  ARGS apply ${_fig} "R4 s=1")
kpo_cli_test(NAME apply.bad_move_parameter EXIT 2 STDERR "first must be upper or lower"
  ARGS apply ${_fig} R1 s=1 first=up sign=+)
kpo_cli_test(NAME apply.move_out_of_range EXIT 2 STDERR "move 2 of 2: R1 s=12 .*out of range 1..9"
  ARGS apply ${_fig} "Ce s=2 terminal=over sign=+" "R1 s=12 first=upper sign=+")
kpo_cli_test(NAME apply.r3_no_triangle EXIT 2 STDERR "no R3 triangle there"
  ARGS apply ${_fig} "R3 i=2 j=4 k=6")
kpo_cli_test(NAME apply.bad_pdata EXIT 2 STDERR "FILE '.*bad_involution.pdata': P-data column 1"
  ARGS apply @DATA@/pdata/bad_involution.pdata)
kpo_cli_test(NAME apply.missing_file EXIT 2 STDERR "cannot open" ARGS apply no_such_file.pdata)
kpo_cli_test(NAME apply.no_arguments EXIT 2 STDERR "usage: kpo apply" ARGS apply)
kpo_cli_test(NAME apply.unknown_option EXIT 2 STDERR "unknown option '--jason'"
  ARGS apply ${_fig} --jason)

# --- identify ---------------------------------------------------------------------------------
kpo_cli_test(NAME identify.fig3_3_ce2 EXIT 0 STDOUT "^Ce s=2 terminal=over sign=\\+\n$"
  ARGS identify ${_fig} ${_ce2})
kpo_cli_test(NAME identify.inverse EXIT 0 STDOUT "^inverse Ce s=2 terminal=over sign=\\+\n$"
  ARGS identify ${_ce2} ${_fig})
kpo_cli_test(NAME identify.identity EXIT 0 STDOUT "^identity\n$" ARGS identify ${_fig} ${_fig})
kpo_cli_test(NAME identify.identity_json EXIT 0 STDOUT "^\\{\"moves\":\\[\"identity\"\\]\\}\n$"
  ARGS identify ${_fig} ${_fig} --json)
kpo_cli_test(NAME identify.json EXIT 0
  STDOUT "^\\{\"moves\":\\[\"Ce s=2 terminal=over sign=\\+\"\\]\\}\n$"
  ARGS identify --json ${_fig} ${_ce2})
kpo_cli_test(NAME identify.no_move EXIT 1 STDOUT "^$" STDERR "no single movement primitive"
  ARGS identify @DATA@/pdata/empty.pdata ${_fig})
kpo_cli_test(NAME identify.no_move_json EXIT 1 STDOUT "^\\{\"moves\":\\[\\]\\}\n$"
  ARGS identify @DATA@/pdata/empty.pdata ${_fig} --json)
kpo_cli_test(NAME identify.reversed_needs_either_end EXIT 1
  ARGS identify ${_fig} @DATA@/pdata/fig3_3_ce2_reversed.pdata)
kpo_cli_test(NAME identify.either_end EXIT 0 STDOUT "^reversed Ce s=2 terminal=over sign=\\+\n$"
  ARGS identify ${_fig} @DATA@/pdata/fig3_3_ce2_reversed.pdata --either-end)
kpo_cli_test(NAME identify.reversed_identity EXIT 0 STDOUT "^reversed identity\n$"
  ARGS identify ${_ce2} @DATA@/pdata/fig3_3_ce2_reversed.pdata --either-end)
kpo_cli_test(NAME identify.stdin EXIT 0 STDIN ${_ce2} STDOUT "^Ce s=2 terminal=over sign=\\+\n$"
  ARGS identify ${_fig} -)
# a curl added to a rope of three identical curls: four R1 answers plus Cs s=1 and Ce s=7
kpo_cli_test(NAME identify.degenerate_curls EXIT 0
  STDOUT "^R1 s=1 first=upper sign=\\+\nR1 s=3 first=upper sign=\\+\nR1 s=5 first=upper sign=\\+\nR1 s=7 first=upper sign=\\+\nCs s=1 terminal=over sign=\\+\nCe s=7 terminal=under sign=\\+\n$"
  ARGS identify @DATA@/pdata/curls3.pdata @DATA@/pdata/curls4.pdata)
kpo_cli_test(NAME identify.both_stdin EXIT 2 STDERR "only one of BEFORE and AFTER"
  ARGS identify - -)
kpo_cli_test(NAME identify.one_argument EXIT 2 STDERR "usage: kpo identify" ARGS identify ${_fig})
kpo_cli_test(NAME identify.bad_pdata EXIT 2 STDERR "AFTER '.*bad_involution.pdata': P-data column 1"
  ARGS identify ${_fig} @DATA@/pdata/bad_involution.pdata)

# A directory is not a P-data file (it let std::ios_base::failure escape, docs/limits.md).
kpo_cli_test(NAME apply.directory EXIT 2 STDERR "cannot read '[^']*pdata' \\(Is a directory\\)"
  ARGS apply @DATA@/pdata "R1 s=1 first=upper sign=+")
