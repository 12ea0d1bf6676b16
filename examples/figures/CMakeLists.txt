# The paper's figures, end to end: DEM kernel runs, fits, predictions, CSV and PNG.
find_package(CLI11 CONFIG REQUIRED)
foreach(figure fig6 fig9)
  add_executable(${figure} ${figure}.cpp)
  target_link_libraries(${figure} PRIVATE crushprob::crushprob crushprob_warnings CLI11::CLI11)
  add_dependencies(${figure} crushprob-dem)
endforeach()
