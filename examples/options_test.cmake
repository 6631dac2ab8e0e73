# ctest driver (examples/CMakeLists.txt): paper_reproduction's command line.
# Every invalid value is refused before anything runs or is written: exit
# status 2, one line on stderr that starts with the program's name (once)
# and names the option and the value. An --out that cannot be made: exit
# status 1, the folder and the OS reason. --opt=value works as --opt value.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
file(WRITE ${WORK}/a_file "not a folder\n")
# The program runs in an empty folder of its own: nothing may appear there.
file(MAKE_DIRECTORY ${WORK}/cwd)

# Runs the program with a short, figure-less run's options followed by ARGN
# (a later option overrides an earlier one), and expects exit status `code`
# and the literal `expected` in its one-line stderr.
function(expect_failure code expected)
  file(REMOVE_RECURSE ${WORK}/out)
  execute_process(COMMAND ${PROGRAM} --no-figures --t-final 0.01 --out ${WORK}/out ${ARGN}
                  WORKING_DIRECTORY ${WORK}/cwd RESULT_VARIABLE r OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(JOIN " " what paper_reproduction ${ARGN})
  if(NOT r STREQUAL "${code}")
    message(FATAL_ERROR "${what}: exit status '${r}', expected ${code}; stderr:\n${err}")
  endif()
  string(FIND "${err}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${what}: stderr does not say '${expected}':\n${err}")
  endif()
  string(REGEX MATCHALL "paper_reproduction" names "${err}")
  list(LENGTH names n)
  if(NOT n EQUAL 1 OR NOT err MATCHES "^paper_reproduction: [^\n]+\n$")
    message(FATAL_ERROR "${what}: expected one line 'paper_reproduction: ...' with the name once, got:\n${err}")
  endif()
  if(code EQUAL 2 AND EXISTS ${WORK}/out)
    message(FATAL_ERROR "${what}: a usage error, yet ${WORK}/out was created")
  endif()
endfunction()

# Usage errors: exit status 2.
expect_failure(2 "--rtol -1 is invalid: must be a finite number >= 0" --rtol -1)
expect_failure(2 "--atol -1 is invalid: must be a finite number >= 0" --atol -1)
expect_failure(2 "--observer-atol -1 is invalid: must be a finite number >= 0" --observer-atol -1)
expect_failure(2 "--rtol -2 is invalid" --rtol=-2)
expect_failure(2 "--rtol nan is invalid" --rtol nan)
expect_failure(2 "--rtol 1e-3x is invalid" --rtol 1e-3x)
expect_failure(2 "--atol inf is invalid" --atol inf)
expect_failure(2 "--atol 0 is invalid: must be > 0 with --rtol 0" --rtol 0 --atol 0)
expect_failure(2 "--t-final 0 is invalid: must be a finite number > 0" --t-final 0)
expect_failure(2 "--integrator foo is invalid: Unknown integrator 'foo'; valid names: 'bdf', 'adams'" --integrator foo)
expect_failure(2 "--variant nope is invalid: must be one of 'nominal', " --variant nope)
expect_failure(2 "--force-repeats 1.5 is invalid: must be an integer >= 1" --force-repeats 1.5)
expect_failure(2 "--bogus" --bogus)
# An output folder that is no name: empty or blank (an unset or mistyped
# shell variable), or the next option taken for the value (`--out $DIR
# --no-figures` with DIR unset). Refused, naming the option; nothing written.
expect_failure(2 "--out '  ' is invalid: must name a folder (it is blank)" --out "  ")
expect_failure(2 "--out '	' is invalid: must name a folder (it is blank)" --out "	")
expect_failure(2 "--out --no-figures is invalid: must name a folder, not an option" --out --no-figures)
expect_failure(2 "--out -x is invalid: must name a folder, not an option (write ./-x" --out=-x)
expect_failure(2 "--scripts '  ' is invalid: must name a folder (it is blank)" --scripts "  ")
expect_failure(2 "--check '  ' is invalid: must name a folder (it is blank)" --check "  ")
# --check of a folder that holds no run: exit status 1, and why.
expect_failure(1 "is not one complete run: no completion marker 'run.json'" --check ${WORK})
execute_process(COMMAND ${PROGRAM} --no-figures --t-final 0.01 --out ""
                WORKING_DIRECTORY ${WORK}/cwd RESULT_VARIABLE r ERROR_VARIABLE err)
if(NOT r EQUAL 2 OR NOT err MATCHES "^paper_reproduction: --out '' is invalid: must name a folder")
  message(FATAL_ERROR "--out '': exit status ${r}, expected 2 and the option named; stderr:\n${err}")
endif()
file(GLOB left RELATIVE ${WORK}/cwd ${WORK}/cwd/* ${WORK}/cwd/.*)
if(left)
  message(FATAL_ERROR "a refused --out wrote into the working directory: ${left}")
endif()
# Run failures: exit status 1, the folder and the OS reason.
expect_failure(1 "cannot create folder '${WORK}/a_file/sub' (Not a directory)" --out ${WORK}/a_file/sub)
expect_failure(1 "cannot create folder '${WORK}/a_file' (File exists)" --out ${WORK}/a_file)

# --opt=value and --opt value: the same run.
execute_process(COMMAND ${PROGRAM} --t-final=0.01 --no-figures --out=${WORK}/equals
                RESULT_VARIABLE r ERROR_VARIABLE err)
if(r OR NOT EXISTS ${WORK}/equals/trace.csv)
  message(FATAL_ERROR "--t-final=0.01 --no-figures --out=DIR: exit status ${r}, no DIR/trace.csv; stderr:\n${err}")
endif()
execute_process(COMMAND ${PROGRAM} --t-final 0.01 --no-figures --out ${WORK}/spaces
                RESULT_VARIABLE r ERROR_VARIABLE err)
if(r OR NOT EXISTS ${WORK}/spaces/trace.csv)
  message(FATAL_ERROR "--t-final 0.01 --no-figures --out DIR: exit status ${r}, no DIR/trace.csv; stderr:\n${err}")
endif()
file(READ ${WORK}/equals/trace.csv equals)
file(READ ${WORK}/spaces/trace.csv spaces)
if(NOT equals STREQUAL spaces)
  message(FATAL_ERROR "${WORK}/equals/trace.csv and ${WORK}/spaces/trace.csv differ")
endif()
string(REGEX MATCHALL "\n" lines "${equals}")
list(LENGTH lines n)
if(NOT n EQUAL 12)  # header + t = 0, 0.001, ..., 0.01
  message(FATAL_ERROR "--t-final=0.01: expected 12 lines in trace.csv, found ${n}")
endif()

# --help: exit status 0, the options and the variants with their descriptions.
execute_process(COMMAND ${PROGRAM} --help RESULT_VARIABLE r OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(r OR NOT out MATCHES "--observer-atol A" OR NOT out MATCHES "Variants:\n  nominal  +the paper's closed loop")
  message(FATAL_ERROR "--help: exit status ${r}; stdout:\n${out}\nstderr:\n${err}")
endif()
