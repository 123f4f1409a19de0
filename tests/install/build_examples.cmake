# cmake -DPREFIX=<hrom install prefix> -DWORK_DIR=... -DEXAMPLES_SRC=<examples/> [-DCONFIG=...]
#       [-DCXX_COMPILER=...] [-DCONSUMER_FLAGS=...] [-DCONFIG_FLAGS=...] -P build_examples.cmake
# Configures and builds examples/ against the installed hrom in PREFIX (find_package only,
# as a user's project would), runs each program and checks what it prints.
cmake_minimum_required(VERSION 3.16)
foreach(v PREFIX WORK_DIR EXAMPLES_SRC)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "build_examples: -D${v}=... is required")
  endif()
endforeach()
if(NOT CONFIG)
  set(CONFIG Release)
endif()
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

set(RUN_TAG build_examples)
include("${CMAKE_CURRENT_LIST_DIR}/run_step.cmake")

# expect(<what> <regex> <text>): the first group of regex in text, in `match`.
function(expect what regex text)
  if(NOT text MATCHES "${regex}")
    message(FATAL_ERROR "build_examples: ${what}: no match for '${regex}' in:\n${text}")
  endif()
  set(match "${CMAKE_MATCH_1}" PARENT_SCOPE)
endfunction()

# 1. Configure and build, with the flags the library was built with (a sanitized
#    libhrom.a needs sanitized programs; the build type's flags keep the cost the same).
set(args)
if(CXX_COMPILER)
  list(APPEND args "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
endif()
if(NOT "${CONFIG_FLAGS}" STREQUAL "")
  string(TOUPPER "${CONFIG}" config_upper)
  list(APPEND args "-DCMAKE_CXX_FLAGS_${config_upper}=${CONFIG_FLAGS}")
endif()
string(TIMESTAMP t0 "%s")
run("configuring examples/" ${CMAKE_COMMAND} -S "${EXAMPLES_SRC}" -B "${WORK_DIR}/build" -DCMAKE_BUILD_TYPE=${CONFIG}
    "-DCMAKE_PREFIX_PATH=${PREFIX}" -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON ${args}
    "-DCMAKE_CXX_FLAGS=${CONSUMER_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${CONSUMER_FLAGS}")
run("building examples/" ${CMAKE_COMMAND} --build "${WORK_DIR}/build" --config ${CONFIG} --parallel 2)
string(TIMESTAMP t1 "%s")
math(EXPR build_s "${t1} - ${t0}")
message(STATUS "build_examples: built in ${build_s} s")
set(bin "${WORK_DIR}/build")

# 2. Run each program. The config is the installed one.
set(ENV{HROM_CONFIG_DIR} "${PREFIX}/share/hrom/config")

run("simulate_walk" "${bin}/simulate_walk")
message(STATUS "simulate_walk:\n${run_out}")
expect("simulate_walk" "walked ([0-9.]+) m in 3\\.50 s on a 0\\.100 m beam, fell: no" "${run_out}")
if(match LESS 0.25 OR match GREATER 0.45)
  message(FATAL_ERROR "build_examples: simulate_walk walked ${match} m, not 0.25 to 0.45 m")
endif()
expect("simulate_walk" "RMS attitude error ([0-9.]+) deg" "${run_out}")
if(NOT match LESS 1.0)
  message(FATAL_ERROR "build_examples: simulate_walk: RMS attitude error ${match} deg, not below 1 deg")
endif()
run("simulate_walk terrain.width=0.2 sim.duration=0.5" "${bin}/simulate_walk" terrain.width=0.2 sim.duration=0.5)
expect("simulate_walk with overrides" "in 0\\.50 s on a 0\\.200 m beam, fell: no" "${run_out}")

run("step_walk" "${bin}/step_walk")
message(STATUS "step_walk:\n${run_out}")
expect("step_walk" "stopped at t = ([0-9.]+) s after [0-9]+ steps, 0\\.2[0-9]* m along the 0\\.080 m beam, fell: no"
       "${run_out}")
# 0.2 m at the gait's 0.1 m/s: about 2 s, well before the walk's 3.5 s.
if(match LESS 1.5 OR match GREATER 2.6)
  message(FATAL_ERROR "build_examples: step_walk stopped at ${match} s, not 1.5 to 2.6 s")
endif()

run("dynamics_jacobian" "${bin}/dynamics_jacobian")
message(STATUS "dynamics_jacobian:\n${run_out}")
expect("dynamics_jacobian" "Jacobian df/d\\(x, u\\): (36 x 52)" "${run_out}")
expect("dynamics_jacobian" "max \\|J_AD - J_FD\\| / \\(1 \\+ \\|J_AD\\|\\) = ([0-9.e+-]+)" "${run_out}")
if(NOT match LESS 1e-6)
  message(FATAL_ERROR "build_examples: dynamics_jacobian: AD and FD differ by ${match}, not below 1e-6")
endif()

run("custom_ocp" "${bin}/custom_ocp")
message(STATUS "custom_ocp:\n${run_out}")
expect("custom_ocp" "status (Solve_Succeeded)" "${run_out}")
expect("custom_ocp" "t_f = ([0-9.]+) s" "${run_out}")
if(NOT (match GREATER 1.0 AND match LESS 20.0))
  message(FATAL_ERROR "build_examples: custom_ocp: t_f = ${match} s is not inside its bounds (1, 20)")
endif()
expect("custom_ocp" "final state: theta = ([0-9.]+) rad" "${run_out}")
if(NOT (match GREATER 3.141592 AND match LESS 3.141594))
  message(FATAL_ERROR "build_examples: custom_ocp: final angle ${match} rad, not pi")
endif()
expect("custom_ocp" "RK4 rollout of the torque: theta\\(t_f\\) = ([0-9.]+) rad" "${run_out}")
if(NOT (match GREATER 3.13 AND match LESS 3.15))
  message(FATAL_ERROR "build_examples: custom_ocp: the RK4 rollout ends at ${match} rad, not near pi")
endif()
message(STATUS "build_examples: ok")
