# kpo invariants FILE [--json] (docs/cli.md).
kpo_cli_test(NAME invariants.trefoil.json EXIT 0
  STDOUT "^\\{\"crossings\":3,\"writhe\":3,\"realisable\":true,\"bracket_virtual\":\\{\"-16\":-1,\"-12\":1,\"-4\":1\\},\"over\":\\{\"jones\":\\{\"1\":1,\"3\":1,\"4\":-1\\},\"alexander\":\\{\"-1\":1,\"0\":-1,\"1\":1\\},\"determinant\":3,\"knot\":\\{\"name\":\"3_1\",\"mirror\":false\\}\\},\"under\":\\{\"jones\":\\{\"1\":1,\"3\":1,\"4\":-1\\}"
  ARGS invariants @DATA@/invariants_trefoil.pdata --json)
kpo_cli_test(NAME invariants.overhand.text EXIT 0
  STDOUT "realisable: yes.*over closure \\(3 crossings\\).*jones: t \\+ t\\^3 - t\\^4.*knot: 3_1\n.*under closure.*jones: 1\n.*knot: 0_1"
  ARGS invariants @DATA@/invariants_overhand.pdata)
kpo_cli_test(NAME invariants.stdin EXIT 0 STDIN @DATA@/invariants_overhand.pdata
  STDOUT "\"over\":\\{\"jones\":\\{\"1\":1,\"3\":1,\"4\":-1\\}.*\"under\":\\{\"jones\":\\{\"0\":1\\},\"alexander\":\\{\"0\":1\\},\"determinant\":1,\"knot\":\\{\"name\":\"0_1\",\"mirror\":null\\}"
  ARGS invariants - --json)
kpo_cli_test(NAME invariants.virtual EXIT 0
  STDOUT "^\\{\"crossings\":3,\"writhe\":1,\"realisable\":false,\"bracket_virtual\":\\{[^}]*\\}\\}\n$"
  ARGS invariants @DATA@/invariants_virtual.pdata --json)
kpo_cli_test(NAME invariants.ambiguous EXIT 0
  STDOUT "\"knot\":null,\"candidates\":\\[\\{\"name\":\"8_16\",\"mirror\":false\\},\\{\"name\":\"10_156\",\"mirror\":false\\}\\]"
  ARGS invariants @DATA@/invariants_8_16.pdata --json)
kpo_cli_test(NAME invariants.empty EXIT 0
  STDOUT "^\\{\"crossings\":0,\"writhe\":0,\"realisable\":true,\"bracket_virtual\":\\{\"0\":1\\},\"over\":\\{\"jones\":\\{\"0\":1\\}"
  STDIN @DATA@/invariants_empty.pdata ARGS invariants - --json)
kpo_cli_test(NAME invariants.bad_pdata EXIT 2 STDERR "column 1"
  STDIN @DATA@/invariants_bad.pdata ARGS invariants -)
kpo_cli_test(NAME invariants.no_file EXIT 2 STDERR "cannot open"
  ARGS invariants @DATA@/no_such_file.pdata)
kpo_cli_test(NAME invariants.usage EXIT 2 STDERR "one P-data FILE" ARGS invariants)
kpo_cli_test(NAME invariants.unknown_option EXIT 2 STDERR "unknown option"
  ARGS invariants @DATA@/invariants_trefoil.pdata --fast)

# Limits and the findings of the first fuzzing run (docs/limits.md).
kpo_cli_test(NAME invariants.curls_1000 EXIT 0
  STDOUT "crossings: 1000\n.*over closure \\(1000 crossings\\).*jones: 1\n.*knot: 0_1"
  ARGS invariants @DATA@/invariants_curls_1000.pdata)
kpo_cli_test(NAME invariants.beyond_the_limit EXIT 2
  STDERR "virtual closure has 150 crossings after removing curls.*limit of 100 .docs/limits.md."
  ARGS invariants @DATA@/invariants_150_twists.pdata)
kpo_cli_test(NAME invariants.directory EXIT 2
  STDERR "cannot read '[^']*data' \\(Is a directory\\)"
  ARGS invariants @DATA@)
kpo_cli_test(NAME invariants.binary_bytes_escaped EXIT 2
  STDERR "row 2, column 2: '\\\\x01\\\\x00\\\\xff\\\\x1b.2J' is not an integer"
  ARGS invariants @DATA@/invariants_binary.pdata)
