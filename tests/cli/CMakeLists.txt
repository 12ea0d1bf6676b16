# The crushprob command-line tool, run as a user would.
if(NOT CRUSHPROB_BUILD_EXAMPLES)
  return()
endif()
set(scenes ${PROJECT_SOURCE_DIR}/examples/scenes)
set(cli $<TARGET_FILE:crushprob-cli>)

add_test(NAME cli_curve_fig6_eq7 COMMAND ${cli} curve ${scenes}/fig6_eq7.json --fbar 20,40,80)
set_tests_properties(cli_curve_fig6_eq7 PROPERTIES PASS_REGULAR_EXPRESSION
  "^F_mean,P,log10_P,abs_error,evaluations,valid\n20,3\\.639100665489[0-9]*e-25,-24\\.439005930711[0-9]*,[^\n]*,true\n40,1\\.998057817283[0-9]*e-09,[^\n]*,true\n80,0\\.000596643247211[0-9]*,")

# One evaluation at 40 N (erfc(√t_hi) provably negligible: t_hi − t_lo = 45 > 53 ln 2 + 4),
# two at 300 N.
add_test(NAME cli_curve_fig6_eq8_flags_outside_domain COMMAND ${cli} curve ${scenes}/fig6_eq8.json --fbar 40,300)
set_tests_properties(cli_curve_fig6_eq8_flags_outside_domain PROPERTIES PASS_REGULAR_EXPRESSION
  "\n40,5\\.944086166546[0-9]*e-07,[^\n]*,1,true\n300,1\\.83[0-9]*,[^\n]*,2,false\n")

add_test(NAME cli_curve_fig9_eq15 COMMAND ${cli} curve ${scenes}/fig9_eq15.json --fbar-range 20:40:2)
set_tests_properties(cli_curve_fig9_eq15 PROPERTIES PASS_REGULAR_EXPRESSION
  "\n20,7\\.951490597876[0-9]*e-14,[^\n]*,true\n40,1\\.926931476530[0-9]*e-07,")

# --interpolate: the same curve from Chebyshev series of ln P (docs/theory.md § 8);
# 200 points repay a panel's nodes, and agree with the points themselves to the tolerance;
# the bench's 20000 points cost well under one evaluation each.
add_test(NAME cli_curve_fig9_eq15_interpolated COMMAND ${cli} curve ${scenes}/fig9_eq15.json --fbar-range 20:40:200 --interpolate)
set_tests_properties(cli_curve_fig9_eq15_interpolated PROPERTIES PASS_REGULAR_EXPRESSION
  "^F_mean,P,log10_P,abs_error,evaluations,valid\n20,7\\.95149059787[0-9]*e-14,[^\n]*,true\n")
add_test(NAME cli_bench_fig9_eq15_interpolated COMMAND ${cli} bench ${scenes}/fig9_eq15.json --fbar-range 10:300:20000 --interpolate)
set_tests_properties(cli_bench_fig9_eq15_interpolated PROPERTIES PASS_REGULAR_EXPRESSION
  "interpolated: yes\n.*evaluations_per_point: 0\\.[0-9]+\n.*invalid_points: 0\n")

# log10_P stays exact where P underflows a double. By hand: ln P ≈ ln(kα/β) + ½ ln(F̄/β)
# − t − ½ ln t with t = βΦ_min/F̄ = 603200, i.e. ln P ≈ −603209.8 and log10 P ≈ −261970.7.
add_test(NAME cli_curve_log10_below_underflow COMMAND ${cli} curve ${scenes}/fig6_eq8.json --fbar 0.001)
set_tests_properties(cli_curve_log10_below_underflow PROPERTIES PASS_REGULAR_EXPRESSION
  "\n0\\.001,0,-261970\\.[67][0-9]+,0,2,true\n")

# Malformed scenes: exit non-zero with one line naming the field.
foreach(case IN ITEMS
    "unknown_type|force\\.type.*unknown type \"gaussian\""
    "missing_parameter|force\\.beta' is missing"
    "non_finite|number overflow parsing '1e999'"
    "inverted_bounds|strength.*'max'.*160"
    "misspelt_parameter|force\\.alpah' is not a parameter"
    "not_a_number|force\\.b' must be a number"
    "needs_size|'size' is missing"
    "bad_json|not valid JSON")
  string(REPLACE "|" ";" parts "${case}")
  list(GET parts 0 name)
  list(GET parts 1 pattern)
  add_test(NAME cli_rejects_${name}
    COMMAND ${CMAKE_COMMAND} -DCLI=${cli} -DSCENE=${CMAKE_CURRENT_SOURCE_DIR}/scenes/${name}.json
            "-DPATTERN=${pattern}" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_rejection.cmake)
endforeach()
