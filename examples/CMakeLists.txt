# Each example lives in its own folder with its own CMakeLists.txt.
file(GLOB CRUSHPROB_EXAMPLE_DIRS CONFIGURE_DEPENDS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS CRUSHPROB_EXAMPLE_DIRS)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
