# CTest runs of the examples (label `example`): a normal run, --help, the CSV output, and bad
# input that must exit with status 2 and name the flag and value.
set(_check ${CMAKE_CURRENT_SOURCE_DIR}/check_run.cmake)

function(nsts_example_test name exe expected_status expected_regex)
  add_test(NAME example.${name}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${exe}> -DSTATUS=${expected_status}
                   "-DREGEX=${expected_regex}" "-DARGS=${ARGN}"
                   -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR} -P ${_check})
  set_tests_properties(example.${name} PROPERTIES LABELS example)
endfunction()

# nsts_example_check(<name> <exe> <status> <regex> [CSV_BEFORE <line>] [VMEM_KB <n>]
#                    [STDOUT_FILE <file>] [LABEL <label>] ARGS <args...>): nsts_example_test with
# the options of check_run.cmake (a CSV that exists before the run, a virtual memory cap, the
# standard output sent to a file) and another label (default example).
function(nsts_example_check name exe expected_status expected_regex)
  cmake_parse_arguments(ARG "" "CSV_BEFORE;VMEM_KB;STDOUT_FILE;LABEL" "ARGS" ${ARGN})
  set(extra "")
  foreach(option CSV_BEFORE VMEM_KB STDOUT_FILE)
    if(DEFINED ARG_${option})
      list(APPEND extra "-D${option}=${ARG_${option}}")
    endif()
  endforeach()
  if(NOT ARG_LABEL)
    set(ARG_LABEL example)
  endif()
  add_test(NAME example.${name}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${exe}> -DSTATUS=${expected_status}
                   "-DREGEX=${expected_regex}" "-DARGS=${ARG_ARGS}" ${extra}
                   -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR} -P ${_check})
  set_tests_properties(example.${name} PROPERTIES LABELS ${ARG_LABEL})
endfunction()

nsts_example_test(ball_runs bouncing_ball 0 "status=success steps=5120 .*err_q_L1="
                  --h 0.0009765625)
nsts_example_test(ball_projected bouncing_ball 0 "integrator=moreau-projected .*status=success"
                  --integrator moreau-projected --h 0.001)
nsts_example_test(oscillator_runs linear_oscillator 0 "status=success .*err_v_inf="
                  --h 0.001 --f -1 --c 0.1)
nsts_example_test(ball_help bouncing_ball 0 "--theta" --help)
nsts_example_test(ball_csv bouncing_ball 0 "CSV t,q,v 0,1,0 rows 66" --h 0.078125
                  --csv ball.csv)
nsts_example_test(ball_bad_h bouncing_ball 2 "--h.*-1" --h -1)
nsts_example_test(ball_bad_theta bouncing_ball 2 "--theta.*1.5" --theta 1.5)
nsts_example_test(ball_bad_gamma bouncing_ball 2 "--gamma.*-0.5" --gamma -0.5)
nsts_example_test(ball_bad_rho bouncing_ball 2 "--rho.*2" --rho 2)
nsts_example_test(ball_bad_number bouncing_ball 2 "--h.*abc" --h abc)
nsts_example_test(ball_bad_f bouncing_ball 2 "--f.*3" --f 3)
nsts_example_test(ball_unknown_flag bouncing_ball 2 "--bogus" --bogus 1)
nsts_example_test(oscillator_bad_m linear_oscillator 2 "--m.*0" --m 0)
nsts_example_test(oscillator_bad_integrator linear_oscillator 2 "--integrator.*rk" --integrator rk)

# lcp_solve on small problem files written here: a solved one, an infeasible one (exit 1), and
# each kind of bad input (exit 2, naming the problem).
set(_lcp_dir ${CMAKE_CURRENT_BINARY_DIR}/lcp_cases)
file(MAKE_DIRECTORY ${_lcp_dir})
file(WRITE ${_lcp_dir}/spd.lcp "2\n2 1\n1 2\n-1 -1\n")            # z = (1/3, 1/3)
file(WRITE ${_lcp_dir}/infeasible.lcp "1\n-1\n-1\n")               # M = [-1], q = [-1]
file(WRITE ${_lcp_dir}/short.lcp "2\n2 1\n1 2\n-1\n")
file(WRITE ${_lcp_dir}/word.lcp "2\n2 1\n1 x\n-1 -1\n")
file(WRITE ${_lcp_dir}/nonsquare.lcp "2\n2 1 0\n1 2 0\n-1 -1\n")
file(WRITE ${_lcp_dir}/huge_n.lcp "1000000000\n1\n-1\n")
# PSD and infeasible (w1 + w2 = -2 for every z): PGS drifts off, z ~ 2e4 with w = (-2, 0).
file(WRITE ${_lcp_dir}/infeasible_psd.lcp "2\n1 -1\n-1 1\n-1 -1\n")
# Copositive, not copositive-plus, with the solution z = (1, 1): Lemke ends on a ray.
file(WRITE ${_lcp_dir}/copositive.lcp "2\n0 1\n1 0\n-1 -1\n")
foreach(solver lemke bpp pgs enumerative newton)
  nsts_example_test(lcp_solve_${solver} lcp_solve 0
                    "^0.333333333.*\n0.333333333.*status=solved"
                    --solver ${solver} ${_lcp_dir}/spd.lcp)
endforeach()
nsts_example_test(lcp_solve_default lcp_solve 0 "solver=lemke status=solved" ${_lcp_dir}/spd.lcp)
nsts_example_test(lcp_solve_infeasible lcp_solve 1 "^0\n.*status=no_solution"
                  ${_lcp_dir}/infeasible.lcp)
nsts_example_test(lcp_solve_short lcp_solve 2 "needs 6 numbers .* got 5" ${_lcp_dir}/short.lcp)
nsts_example_test(lcp_solve_word lcp_solve 2 "entry 4 is not a finite number: 'x'"
                  ${_lcp_dir}/word.lcp)
nsts_example_test(lcp_solve_nonsquare lcp_solve 2 "non-square 3 x 2" ${_lcp_dir}/nonsquare.lcp)
nsts_example_test(lcp_solve_missing lcp_solve 2 "cannot be opened" ${_lcp_dir}/none.lcp)
nsts_example_test(lcp_solve_omega lcp_solve 2 "--omega = 1.5 applies to --solver pgs only"
                  --omega 1.5 ${_lcp_dir}/spd.lcp)
# Tunables out of range never reach a backend: NaN (which every comparison lets through),
# negative, a tolerance of 1 or more (it would accept z = 0 on a problem without a solution);
# one short line naming the flag, the value and the range (the whole output: ^...$).
nsts_example_test(lcp_solve_tol_nan lcp_solve 2
                  "^lcp_solve: --tol = nan: must be a number in [(]0, 1[)]\n$"
                  --tol nan ${_lcp_dir}/spd.lcp)
nsts_example_test(lcp_solve_tol_one lcp_solve 2
                  "^lcp_solve: --tol = 1: must be a number in [(]0, 1[)]\n$"
                  --tol 1 ${_lcp_dir}/spd.lcp)
nsts_example_test(lcp_solve_tol_negative lcp_solve 2
                  "^lcp_solve: --tol = -1: must be a number in [(]0, 1[)]\n$"
                  --tol -1 ${_lcp_dir}/spd.lcp)
nsts_example_test(lcp_solve_tol_word lcp_solve 2 "^lcp_solve: --tol = abc: not a number"
                  --tol abc ${_lcp_dir}/spd.lcp)
nsts_example_test(lcp_solve_omega_nan lcp_solve 2
                  "^lcp_solve: --omega = nan: must be a number in [(]0, 2[)]\n$"
                  --solver pgs --omega nan ${_lcp_dir}/spd.lcp)
nsts_example_test(lcp_solve_max_iter_negative lcp_solve 2
                  "^lcp_solve: --max-iter = -1: must be an integer in [[]1, 2147483647[]]\n$"
                  --max-iter -1 ${_lcp_dir}/spd.lcp)
nsts_example_test(lcp_solve_directory lcp_solve 2 "FILE = .*lcp_cases: is a directory"
                  ${_lcp_dir})
nsts_example_test(lcp_solve_huge_n lcp_solve 2
                  "huge_n.lcp: the dimension n = 1000000000 is above the limit 100000"
                  ${_lcp_dir}/huge_n.lcp)
# Statuses named for what they prove: PGS's diverging iterate on an infeasible PSD problem passes
# the componentwise measure at 1e-3 but not the data-relative one; Lemke's ray on a copositive
# problem that has a solution.
nsts_example_test(lcp_solve_roundoff_limited lcp_solve 1 "status=roundoff_limited"
                  --solver pgs --tol 1e-3 ${_lcp_dir}/infeasible_psd.lcp)
nsts_example_test(lcp_solve_ray lcp_solve 1 "solver=lemke status=ray_termination"
                  ${_lcp_dir}/copositive.lcp)
nsts_example_test(lcp_solve_copositive_enumerative lcp_solve 0 "^1\n1\n.*status=solved"
                  --solver enumerative ${_lcp_dir}/copositive.lcp)

# The RK–Moreau hybrids: a run of each, and a tableau that does not belong to the integrator.
nsts_example_test(ball_rk_moreau bouncing_ball 0
                  "integrator=rk-moreau tableau=radau5 C=1 .*status=success steps=80 .*critical_windows="
                  --integrator rk-moreau --tableau radau5 --h 0.0625)
nsts_example_test(oscillator_he_rk_moreau linear_oscillator 0
                  "integrator=he-rk-moreau tableau=rk4 C=0.5 .*status=success .*err_q_inf=[0-9.]+e-0[6-9]"
                  --integrator he-rk-moreau --tableau rk4 --C 0.5 --h 0.03125 --f -1)
nsts_example_test(ball_bad_tableau bouncing_ball 2 "--tableau.*rk4.*radau3"
                  --integrator rk-moreau --tableau rk4)
nsts_example_test(oscillator_tableau_without_rk linear_oscillator 2 "--tableau.*radau5"
                  --tableau radau5)
nsts_example_test(ball_bad_window_constant bouncing_ball 2 "--C.*0" --integrator rk-moreau --C 0)

# Adaptive Moreau (the paper's Section 4; the guard: include/nsts/integrators/README.md): the
# guarded rule reaches q_L1 ~ 5e-6 on the ball at tol 1e-6 (2e-6 with --p 1); the paper's rule
# stalls near 3e-2 with a deep accepted penetration; tolerances and --p are checked and belong
# to the adaptive integrators only.
nsts_example_test(ball_adaptive_moreau bouncing_ball 0
                  "integrator=adaptive-moreau atol=.* guard=1 .*status=success .*err_q_L1=[0-9.]+e-0[6-9] .*rejected_steps=[1-9]"
                  --integrator adaptive-moreau --atol 1e-6 --rtol 1e-6 --h 0.001)
nsts_example_test(ball_adaptive_moreau_paper bouncing_ball 0
                  "integrator=adaptive-moreau-paper .*guard=0 .*status=success .*err_q_L1=[0-9.]+e-0[12] .*min_q=-[0-9.]+e-0[12]"
                  --integrator adaptive-moreau-paper --atol 1e-6 --rtol 1e-6 --h 0.001)
nsts_example_test(oscillator_adaptive_moreau linear_oscillator 0
                  "integrator=adaptive-moreau .*status=success .*err_q_L1=[0-9.]+e-0[4-6]"
                  --integrator adaptive-moreau --atol 1e-5 --rtol 1e-5 --f -1)
nsts_example_test(ball_adaptive_moreau_p1 bouncing_ball 0
                  "integrator=adaptive-moreau .*guard=1 p=1 .*status=success .*err_q_L1=[0-9.]+e-0[6-9]"
                  --integrator adaptive-moreau --atol 1e-6 --rtol 1e-6 --h 0.001 --p 1)
nsts_example_test(ball_bad_p bouncing_ball 2 "--p.*2" --integrator adaptive-moreau --p 2)
nsts_example_test(ball_p_without_adaptive bouncing_ball 2 "--p.*only for --integrator adaptive"
                  --p 1)
nsts_example_test(ball_adaptive_csv bouncing_ball 0 "status=success.*CSV t,q,v 0,1,0 rows"
                  --integrator adaptive-moreau --atol 1e-4 --csv ball_adaptive.csv)
nsts_example_test(ball_bad_atol bouncing_ball 2 "--atol.*0" --integrator adaptive-moreau --atol 0)
nsts_example_test(ball_bad_rtol bouncing_ball 2 "--rtol.*-1" --integrator adaptive-moreau --rtol -1)
nsts_example_test(ball_atol_without_adaptive bouncing_ball 2 "--atol.*only for --integrator adaptive"
                  --atol 1e-3)

# The precision-work programs (bench/precision_work.py --quick: 3 points per method and scene,
# one run at a time, then bench/precision_charts.py) into a scratch directory of the build tree;
# checks the CSV, JSON, PNG files and results.md. Needs NSTS_PYTHON3 with matplotlib (found by
# the top-level CMakeLists.txt before this directory).
if(NSTS_PYTHON3 AND NSTS_PYTHON3_HAS_MATPLOTLIB)
  add_test(NAME example.precision_work_quick
           COMMAND ${CMAKE_COMMAND} "-DPYTHON=${NSTS_PYTHON3}" "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}"
                   "-DBIN_DIR=$<TARGET_FILE_DIR:bouncing_ball>"
                   "-DOUT=${CMAKE_CURRENT_BINARY_DIR}/precision_work_quick"
                   -P ${PROJECT_SOURCE_DIR}/bench/precision_work_test.cmake)
  set_tests_properties(example.precision_work_quick PROPERTIES LABELS example TIMEOUT 300)
endif()

# The event-driven integrator (SUNDIALS CVODE, optional component sundials): the oscillator's
# impact times to the tolerance; the ball's accumulation ends on the guard (exit 1, status
# event_accumulation) or, with --rest-heuristic, at rest at T; without the component the
# integrator is rejected (exit 2).
if(TARGET nsts::sundials)
  nsts_example_test(oscillator_event_driven linear_oscillator 0
                    "integrator=event-driven atol=1e-10 .*status=success .*err_q_inf=[0-9.]+e-(09|1[0-9]) .*impacts=2"
                    --integrator event-driven --atol 1e-10 --rtol 1e-10 --h 0.015625)
  nsts_example_test(ball_event_driven_accumulation bouncing_ball 1
                    "integrator=event-driven .*heuristic=0 .*status=event_accumulation .*integration stopped at t = 2.99[89]"
                    --integrator event-driven --atol 1e-8 --rtol 1e-8 --h 0.015625)
  nsts_example_test(ball_event_driven_heuristic bouncing_ball 0
                    "integrator=event-driven .*heuristic=1 .*status=success .*err_q_inf=[0-9.]+e-(0[89]|1[0-9])"
                    --integrator event-driven --atol 1e-10 --rtol 1e-10 --h 0.015625 --rest-heuristic)
  nsts_example_test(ball_event_driven_bad_rtol bouncing_ball 2 "rtol = 0"
                    --integrator event-driven --rtol 0)
else()
  nsts_example_test(ball_event_driven_absent bouncing_ball 2 "--integrator.*event-driven.*SUNDIALS"
                    --integrator event-driven)
endif()
nsts_example_test(ball_heuristic_without_event_driven bouncing_ball 2
                  "--rest-heuristic.*only for --integrator event-driven" --rest-heuristic)

# Long runs, numerical failure, bad values found by the scene or the loop: never a crash, never a
# silent wrong result.
# The error measurement streams (memory independent of the number of steps): 5·10⁵ steps of the
# ball fit in 400 MB of virtual memory (about 30 MB resident; keeping the trajectory and the
# sampled exact graph took 650 MB resident, and std::bad_alloc at 10⁷ steps). ulimit -v does
# not go with AddressSanitizer's shadow memory: not under NSTS_SANITIZE.
if(NOT NSTS_SANITIZE)
  nsts_example_check(ball_long_run_in_bounded_memory bouncing_ball 0
                     "steps=500000 .*err_q_L1=1\\.[0-9]+e-04 .*err_q_hausdorff=1\\.166620e-04"
                     VMEM_KB 400000 ARGS --h 1e-4 --T 50)
  # Out of memory is a message and exit 1, not an abort: the ball with rho = 1 bounces every
  # 2 time units, and its exact solution's 999,999 flights on [0, 2e6] do not fit in 60 MB.
  nsts_example_check(ball_out_of_memory_is_reported bouncing_ball 1 "bouncing_ball: out of memory"
                     VMEM_KB 60000 ARGS --rho 1 --T 1999999 --h 1e4)
  # A valid long run measured past the in-memory measurement's 10⁸ samples (which ended it with
  # "invalid parameter: max_spacing" after all the work): about 10 s, label long.
  nsts_example_check(oscillator_run_past_1e8_samples linear_oscillator 0
                     "status=success steps=1260000 .*err_q_hausdorff=[0-9.]+e-0[0-9]"
                     LABEL long ARGS --T 12600 --h 0.01)
endif()
# A step count beyond the loop's limit (h = 1e-300 over [0, 5]: 5e300 steps, beyond even the
# range of its counter) is rejected, naming h, T and the limit (it ran 0 steps and exited 0 with
# NaN errors).
nsts_example_test(ball_step_count_beyond_the_limit bouncing_ball 2
                  "invalid parameter: h = 1e-300: gives .* steps over \\[t0, T\\] = \\[0, 5\\]: more than the limit of 281474976710656"
                  --h 1e-300)
# Horizons with more impacts than the exact solution keeps (rho = 1: 5·10⁷ bounces up to 1e8):
# refused by name (it died of std::bad_alloc).
nsts_example_test(ball_too_many_impacts bouncing_ball 2
                  "invalid parameter: T = 100000000: the solution has more than 1000000 impacts"
                  --rho 1 --T 1e8 --h 1e7)
nsts_example_test(oscillator_too_many_impacts linear_oscillator 2
                  "invalid parameter: T = 100000000: the solution has more than 1000000 impacts"
                  --rho 1 --T 1e8 --h 1e7)
# A measurement that would sample the exact solution at more than 1e10 points is refused
# before the run.
nsts_example_test(ball_measurement_too_long bouncing_ball 2
                  "invalid parameter: T = 10000000: the error measurement samples the exact solution every"
                  --T 1e7 --h 1e-3)
# Parameters whose derived quantities overflow name the cause (it ended on "e[0] = -nan").
nsts_example_test(oscillator_overflowing_frequency linear_oscillator 2
                  "invalid parameter: k/m = inf: must be finite: the natural frequency sqrt\\(k/m\\) overflows"
                  --m 1e-300 --k 1e300)
nsts_example_test(ball_overflowing_energy bouncing_ball 2
                  "invalid parameter: v0\\^2 \\+ \\(k/m\\) q0\\^2 - 2 \\(f/m\\) q0 = inf"
                  --f -1e300 --q0 1e300)
# θ = 0 on a stiff oscillator with a large step blows up, the overflow reaching the LCP of a
# contact step: non_finite, exit 1 (it said lcp_failed).
nsts_example_test(oscillator_overflow_is_non_finite linear_oscillator 1
                  "status=non_finite steps=449 .*integration stopped at t = 22.45[0-9]*: non_finite"
                  --theta 0 --k 1e4 --h 0.05 --T 100)
# A window constant that makes the window longer than the step: capped, said on stderr, and
# the ball still bounces (with C = 1e20 it was closed onto the ground at t = 0: q_L1 = 0.86).
nsts_example_test(ball_window_longer_than_the_step bouncing_ball 0
                  "C=1e\\+20 .*status=success .*err_q_L1=[0-9.]+e-04 .*note: --C = 1e\\+20: the critical window C h\\^6 = 86.7362 exceeds the step"
                  --integrator rk-moreau --C 1e20)
# CSV write errors are reported (exit 1, naming the file); a run refused for a bad value
# creates no CSV and leaves an existing one as it was; a summary that cannot be written is an
# error too.
nsts_example_test(ball_csv_write_error bouncing_ball 1
                  "status=success .*bouncing_ball: --csv = /dev/full: write failed \\(No space left on device\\)"
                  --csv /dev/full)
nsts_example_test(oscillator_csv_not_created_by_a_refused_run linear_oscillator 2
                  "invalid parameter: k/m = inf.*CSV absent" --m 1e-300 --k 1e300
                  --csv refused_run.csv)
nsts_example_check(oscillator_csv_kept_by_a_refused_run linear_oscillator 2
                   "invalid parameter: k/m = inf.*CSV keep me  rows 1" CSV_BEFORE "keep me"
                   ARGS --m 1e-300 --k 1e300 --csv kept_by_refused_run.csv)
nsts_example_check(ball_csv_replaces_an_existing_file bouncing_ball 0
                   "status=success.*CSV t,q,v 0,1,0 rows 66" CSV_BEFORE "old contents"
                   ARGS --h 0.078125 --csv replaced.csv)
nsts_example_check(ball_summary_write_error bouncing_ball 1
                   "bouncing_ball: writing the summary to standard output failed"
                   STDOUT_FILE /dev/full ARGS --h 0.0625)

# multibody (the column of balls, the rocking block, the double pendulum against a wall): each
# scene with a few integrators, a column of 20 balls, --rho reaching the contacts (ρ = 1 keeps
# the pendulum's energy through its impacts), --help, the CSV (header, first row, then one row
# per observed state: `rows` counts the header too), and bad input (exit 2 naming the flag and
# the value, no CSV written).
nsts_example_test(multibody_column_rk_moreau multibody 0
                  "^scene=column n=5 integrator=rk-moreau tableau=radau5 C=1 .*status=success t_end=2 steps=200 .*energy0=.* energy=.* max_penetration=.* final_speed=.* critical_windows="
                  --scene column --integrator rk-moreau --h 0.01 --T 2)
nsts_example_test(multibody_column_default_moreau multibody 0
                  "^scene=column n=5 integrator=moreau theta=0.5 .*status=success t_end=2 steps=200 "
                  --h 0.01 --T 2)
nsts_example_test(multibody_column_20_balls multibody 0
                  "^scene=column n=20 integrator=he-rk-moreau tableau=rk4 .*status=success t_end=2 "
                  --n 20 --integrator he-rk-moreau --h 0.01 --T 2)
nsts_example_test(multibody_block_moreau multibody 0
                  "^scene=block n=3 integrator=moreau .*status=success t_end=2 steps=200 "
                  --scene block --integrator moreau --h 0.01 --T 2)
nsts_example_test(multibody_block_adaptive_moreau multibody 0
                  "^scene=block n=3 integrator=adaptive-moreau atol=.* guard=1 p=0 .*status=success .*h_max_used="
                  --scene block --integrator adaptive-moreau --h 0.01 --T 2)
nsts_example_test(multibody_double_pendulum_he_rk_moreau multibody 0
                  "^scene=double-pendulum n=2 integrator=he-rk-moreau tableau=rk4 .*status=success t_end=2 steps=200 "
                  --scene double-pendulum --integrator he-rk-moreau --h 0.01 --T 2)
nsts_example_test(multibody_double_pendulum_projected multibody 0
                  "^scene=double-pendulum n=2 integrator=moreau-projected .*status=success .*max_penetration=0\\.000000e\\+00 "
                  --scene double-pendulum --integrator moreau-projected --h 0.01 --T 2)
nsts_example_test(multibody_help multibody 0 "--scene.*--n.*--rho.*--integrator.*--csv" --help)
nsts_example_test(multibody_csv multibody 0
                  "status=success.*CSV t,q0,q1,q2,v0,v1,v2 0,0,0\\.51746876596837854,0\\.10000000000000001,0,0,0 rows 12"
                  --scene block --h 0.1 --T 1 --csv multibody_block.csv)
nsts_example_test(multibody_csv_column multibody 0
                  "n=3 .*status=success.*CSV t,q0,q1,q2,v0,v1,v2 0,0\\.15000000000000002,0\\.40000000000000002,0\\.65000000000000013,0,0,0 rows 22"
                  --n 3 --h 0.1 --T 2 --csv multibody_column.csv)
nsts_example_test(multibody_bad_scene multibody 2 "--scene.*bogus" --scene bogus)
nsts_example_test(multibody_bad_n multibody 2 "--n: 0 must be an integer in \\[1, 1000\\]" --n 0)
nsts_example_test(multibody_n_not_integer multibody 2 "--n: 2\\.5 must be an integer" --n 2.5)
nsts_example_test(multibody_n_without_column multibody 2 "--n: 3: only for --scene column"
                  --n 3 --scene block)
nsts_example_test(multibody_bad_rho multibody 2 "--rho: 2 must lie in \\[0, 1\\]" --rho 2)
nsts_example_test(multibody_bad_h multibody 2 "--h: -1 must be > 0" --h -1)
nsts_example_test(multibody_csv_not_created_by_bad_input multibody 2 "--n: 0 .*CSV absent"
                  --n 0 --csv multibody_refused.csv)
# --reference: a reference run writes its CSV (fixture), then the errors against it. The run
# that repeats the reference exactly measures 0 in every norm; a coarser one measures errors;
# runs off its grid, beyond its end, adaptive or of another scene are refused (exit 2).
nsts_example_test(multibody_reference_written multibody 0 "status=success.*rows 1026"
                  --scene double-pendulum --integrator rk-moreau --h 0.0009765625 --T 1
                  --csv multibody_pendulum_reference.csv)
nsts_example_test(multibody_reference_self multibody 0
                  "err_q_L1=0\\.000000e\\+00 err_v_L1=0\\.000000e\\+00 err_q_hausdorff=0\\.000000e\\+00 err_v_hausdorff=0\\.000000e\\+00"
                  --scene double-pendulum --integrator rk-moreau --h 0.0009765625 --T 1
                  --reference multibody_pendulum_reference.csv)
nsts_example_test(multibody_reference_errors multibody 0
                  "status=success .*err_q_L1=[1-9]\\.[0-9]*e-0[1-3] err_v_L1=[1-9]"
                  --scene double-pendulum --h 0.0078125 --T 1
                  --reference multibody_pendulum_reference.csv)
nsts_example_test(multibody_reference_off_grid multibody 2
                  "--h = 0\\.001: must be a multiple of the reference's spacing 0\\.0009765625"
                  --scene double-pendulum --h 0.001 --T 1
                  --reference multibody_pendulum_reference.csv)
nsts_example_test(multibody_reference_too_short multibody 2
                  "--T = 2: must be at most the reference's end 1"
                  --scene double-pendulum --h 0.0078125 --T 2
                  --reference multibody_pendulum_reference.csv)
nsts_example_test(multibody_reference_adaptive multibody 2
                  "--reference: needs a run on a grid .* not --integrator adaptive-moreau"
                  --scene double-pendulum --integrator adaptive-moreau --T 1
                  --reference multibody_pendulum_reference.csv)
nsts_example_test(multibody_reference_other_scene multibody 2
                  "--reference = multibody_pendulum_reference\\.csv: header 't,q0,q1,v0,v1', expected 't,q0,q1,q2,v0,v1,v2'"
                  --scene block --h 0.0078125 --T 1 --reference multibody_pendulum_reference.csv)
nsts_example_test(multibody_reference_missing multibody 2
                  "--reference = no_such_file\\.csv: cannot be opened"
                  --scene double-pendulum --T 1 --reference no_such_file.csv)
set_tests_properties(example.multibody_reference_written PROPERTIES
                     FIXTURES_SETUP multibody_reference)
set_tests_properties(example.multibody_reference_self example.multibody_reference_errors
                     example.multibody_reference_off_grid example.multibody_reference_too_short
                     example.multibody_reference_adaptive example.multibody_reference_other_scene
                     PROPERTIES FIXTURES_REQUIRED multibody_reference)
if(TARGET nsts::sundials)
  nsts_example_test(multibody_double_pendulum_event_driven_elastic multibody 0
                    "^scene=double-pendulum n=2 integrator=event-driven .*status=success .*energy0=-2\\.4045000000000001 energy=-2\\.404500.* impacts=3 "
                    --scene double-pendulum --rho 1 --integrator event-driven --atol 1e-10
                    --rtol 1e-10 --h 0.01 --T 2)
  nsts_example_test(multibody_column_event_driven_heuristic multibody 0
                    "^scene=column n=5 integrator=event-driven .*heuristic=1 .*status=success t_end=2 "
                    --integrator event-driven --rest-heuristic --h 0.01 --T 2)
  nsts_example_test(multibody_block_event_driven_accumulation multibody 1
                    "status=event_accumulation .*integration stopped at t = 0\\.19[0-9]*: event_accumulation"
                    --scene block --integrator event-driven --h 0.01 --T 2)
endif()
