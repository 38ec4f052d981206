# libFuzzer harnesses of kpo's input-facing entry points (docs/limits.md, "Fuzzing"): one executable
# kpo_fuzz_<name> per tests/fuzz/<name>.cpp, built with -fsanitize=fuzzer,address,undefined and
# kpo's assertions on. `fuzz.<name>` tests replay the seed corpus tests/fuzz/corpus/<name>/.
# scripts/fuzz.sh builds them in build/fuzz and runs each for a given time.
set(KPO_FUZZERS pdata_text move_text pdata_json camera_json kdata_json plan_json png vision_frame
    pa10_ik)
foreach(name IN LISTS KPO_FUZZERS)
  set(_exe kpo_fuzz_${name})
  add_executable(${_exe} ${name}.cpp)
  target_link_libraries(${_exe} PRIVATE kpo::kpo kpo_dev_flags)
  if(name MATCHES "json")
    target_link_libraries(${_exe} PRIVATE kpo::json)
  elseif(name STREQUAL "png")
    target_link_libraries(${_exe} PRIVATE kpo::png)
  endif()
  target_compile_options(${_exe} PRIVATE -fsanitize=fuzzer,address,undefined
                         -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(${_exe} PRIVATE -fsanitize=fuzzer,address,undefined)
  add_test(NAME fuzz.${name}
           COMMAND ${_exe} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz)
endforeach()
