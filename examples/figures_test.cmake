# ctest driver (examples/CMakeLists.txt): the main job's figures for a variant
# that lacks some signals. rigid_control_only has no observer (its trace's
# x̂ columns are all nan) and diverges at 0.387 s: the figures of the signals
# it has must be written, those of x̂ skipped, and nothing left half-written.
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${PROGRAM} --variant rigid_control_only --out ${WORK}
                RESULT_VARIABLE r OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(r)
  message(FATAL_ERROR "paper_reproduction failed (${r}):\n${out}${err}")
endif()
if(err MATCHES "gnuplot exited")
  message(FATAL_ERROR "gnuplot failed:\n${err}")
endif()
set(expected fig01_motor_angle_1 fig02_motor_angle_2 fig03_motor_velocity_1 fig04_motor_velocity_2
             fig05_force fig10_x_tracking_error fig11_friction_estimate)
foreach(f ${expected})
  foreach(ext png svg)
    if(NOT EXISTS ${WORK}/figures/${f}.${ext})
      message(FATAL_ERROR "missing figure ${WORK}/figures/${f}.${ext}; stderr:\n${err}")
    endif()
  endforeach()
endforeach()
file(GLOB written RELATIVE ${WORK}/figures ${WORK}/figures/*)
list(LENGTH written n)
if(NOT n EQUAL 14)
  message(FATAL_ERROR "expected exactly the 14 figure files of the signals the variant has, found ${n}: ${written}")
endif()
