# ctest driver (examples/CMakeLists.txt): every file paper_reproduction
# writes lands inside the folder it was given, figures (gnuplot) and SVG views
# (dot) included, also when the folder's name has a space and a quote (which
# once broke gnuplot's command line, so the run got no figures), and with
# --all-variants (DIR/<variant>/, DIR/ablations.*, DIR/figures/ablation_*).
# The program runs in an empty working directory with TMPDIR set to an empty
# folder; both must stay empty. Needs gnuplot and dot (registered only then).
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/cwd ${WORK}/tmp)
set(dir "${WORK}/runs/it's a run")

function(run_into)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env TMPDIR=${WORK}/tmp ${PROGRAM} --t-final 0.05 --out ${dir} ${ARGN}
                  WORKING_DIRECTORY ${WORK}/cwd RESULT_VARIABLE r OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(r)
    message(FATAL_ERROR "paper_reproduction --out '${dir}' ${ARGN}: exit status ${r}; stderr:\n${err}")
  endif()
  if(err MATCHES "gnuplot exited|dot exited|warning")
    message(FATAL_ERROR "paper_reproduction --out '${dir}' ${ARGN}: a helper failed:\n${err}")
  endif()
  foreach(empty cwd tmp)
    file(GLOB left RELATIVE ${WORK}/${empty} ${WORK}/${empty}/* ${WORK}/${empty}/.*)
    if(left)
      message(FATAL_ERROR "paper_reproduction ${ARGN} wrote into ${WORK}/${empty}: ${left}")
    endif()
  endforeach()
  # The folder holds this one run, whole.
  execute_process(COMMAND ${PROGRAM} --check ${dir} RESULT_VARIABLE r OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(r)
    message(FATAL_ERROR "paper_reproduction --check '${dir}' after a run ${ARGN}: exit status ${r}:\n${out}${err}")
  endif()
  # Nothing beside the run folder.
  file(GLOB_RECURSE all LIST_DIRECTORIES false RELATIVE ${WORK} ${WORK}/*)
  foreach(f ${all})
    string(FIND "${WORK}/${f}" "${dir}/" at)
    if(NOT at EQUAL 0)
      message(FATAL_ERROR "paper_reproduction ${ARGN} wrote ${WORK}/${f}, outside ${dir}")
    endif()
  endforeach()
endfunction()

function(expect_files)
  foreach(f ${ARGN})
    if(NOT EXISTS "${dir}/${f}")
      file(GLOB have RELATIVE ${dir} ${dir}/*)
      message(FATAL_ERROR "missing ${dir}/${f}; the folder holds: ${have}")
    endif()
  endforeach()
endfunction()

# One variant, with figures and SVG views.
run_into()
expect_files(trace.csv metrics.json metrics.md diagram.dot diagram.svg diagram_overview.dot diagram_overview.svg
             run.json figures/fig01_motor_angle_1.png figures/fig01_motor_angle_1.svg figures/fig11_friction_estimate.svg)

# Every variant: DIR/<variant>/ (with its figures), the tables, the overlays.
file(REMOVE_RECURSE ${WORK}/runs)
run_into(--all-variants)
expect_files(ablations.md ablations.csv run.json figures/ablation_x_error.png figures/ablation_force_error.svg
             nominal/trace.csv nominal/metrics.json nominal/diagram.svg
             nominal/figures/fig05_force.png rigid_control_only/metrics.json)

# A figure the run did not write (another run's) is found by --check.
file(WRITE "${dir}/nominal/figures/fig99_stray.png" "not of this run")
execute_process(COMMAND ${PROGRAM} --check ${dir} RESULT_VARIABLE r OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT r EQUAL 1 OR NOT err MATCHES "'nominal/figures/fig99_stray.png' is not listed in 'run.json'")
  message(FATAL_ERROR "--check with a stray figure: exit status ${r}, expected 1 naming the file:\n${out}${err}")
endif()
