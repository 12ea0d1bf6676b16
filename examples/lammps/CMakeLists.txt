# The LAMMPS deck's companion: reduces the deck's dumps to F̄, sigma_zz and
# normalised samples per snapshot (see docs/lammps.md). The deck itself is
# run by the lammps_deck test (tests/io/).
add_executable(crushprob_lammps_reduce reduce_dumps.cpp)
target_link_libraries(crushprob_lammps_reduce PRIVATE crushprob::crushprob crushprob_warnings)

if(CRUSHPROB_BUILD_TESTS)
  # On the hand-written fixtures of tests/io/data (one wall fix, 'bot'; no
  # margin, three spheres): snapshot 1000 has maxima 8, 12.5, 12.5 N
  # (F̄ = 11), snapshot 2000 has 20.25, 20.25, 9.5 N (F̄ = 50/3).
  add_test(NAME lammps_reduce_fixtures
    COMMAND crushprob_lammps_reduce
      ${PROJECT_SOURCE_DIR}/tests/io/data/lammps_atoms.dump
      ${PROJECT_SOURCE_DIR}/tests/io/data/lammps_contacts.dump --margin 0 --walls bot)
  set_tests_properties(lammps_reduce_fixtures PROPERTIES
    PASS_REGULAR_EXPRESSION "1000 3 2 1 3 11 [^\n]*\n2000 3 2 1 3 16\\.66666667")
endif()
