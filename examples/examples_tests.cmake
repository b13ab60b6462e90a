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

# Adaptive Moreau (SPEC §5): the guarded rule reaches q_L1 ~ 5e-6 on the ball at tol 1e-6 (2e-6
# with --p 1); the paper's rule stalls near 3e-2 with a deep accepted penetration; tolerances
# and --p are checked and belong to the adaptive integrators only.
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
