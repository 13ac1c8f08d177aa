# The fuzz harnesses of every reader (README.md here). With MDNPG_FUZZ (clang, sanitizers on) each
# is a libFuzzer binary; otherwise the same harness is linked with replay_main.cpp. Either way
# fuzz.corpus.<name> runs it once on every input of corpus/<name> (the seeds and every past
# finding), so a reader that regresses on one of them fails the suite in every build.
set(MDNPG_FUZZ_HARNESSES
    "model_json=mdnpg::tabular" "cassandra=mdnpg::tabular" "theta=mdnpg::tabular"
    "matrix=mdnpg::core" "edge_list=mdnpg::core" "trace=mdnpg::core"
    "rate_cell=mdnpg::verify" "report_inputs=mdnpg::reports" "audit_trace=mdnpg::verify"
    "collaborative=mdnpg::tabular")
# The replay driver of the g++ builds, compiled once for every harness.
if(NOT MDNPG_FUZZ)
  add_library(mdnpg_fuzz_replay OBJECT replay_main.cpp)
  target_link_libraries(mdnpg_fuzz_replay PRIVATE mdnpg::tabular mdnpg_warnings)
endif()
foreach(entry ${MDNPG_FUZZ_HARNESSES})
  string(REPLACE "=" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 dep)
  if(MDNPG_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${name} fuzz_${name}.cpp $<TARGET_OBJECTS:mdnpg_fuzz_replay>)
  endif()
  target_link_libraries(fuzz_${name} PRIVATE ${dep} mdnpg_warnings)
  target_compile_definitions(fuzz_${name} PRIVATE MDNPG_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/verify/examples")
  add_test(NAME fuzz.corpus.${name} COMMAND fuzz_${name} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz.corpus.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
endforeach()
