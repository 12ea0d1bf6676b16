# Runs fig6 and fig9 on 500 spheres to strain 0.06 and checks that every CSV
# exists with rows (a small sample may see no crush before 0.06, so the
# reported first-crush force may be nan: that is a result, not a failure).
file(REMOVE_RECURSE ${OUT})
foreach(step IN ITEMS
    "${FIG6};--particles;500;--threads;1;--strain-max;0.06;--out;${OUT}/fig6"
    "${FIG9};--particles;500;--threads;1;--strain-max;0.06;--out;${OUT}/fig9;--nocrush;${OUT}/fig6/nocrush")
  execute_process(COMMAND ${step} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${step} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
  if(NOT out MATCHES "wrote CSV and PNG files")
    message(FATAL_ERROR "no completion line in:\n${out}")
  endif()
endforeach()
foreach(file IN ITEMS fig6/fig1_contact_force_pdf.csv fig6/fig2_max_force_pdf.csv fig6/fig3_strengths.csv
                      fig6/fig4_stress_crush_rate.csv fig6/fig6_probability.csv fig6/fig6_simulation.csv
                      fig9/fig5_stress_crush_rate.csv fig9/fig7_mean_force_by_radius.csv fig9/fig8_pdf_by_radius.csv
                      fig9/fig9_probability.csv fig9/fig9_simulation.csv fig9/grading_survival_by_size.csv)
  file(STRINGS ${OUT}/${file} lines)
  list(LENGTH lines n)
  if(n LESS 3)
    message(FATAL_ERROR "${file} has ${n} lines")
  endif()
endforeach()
