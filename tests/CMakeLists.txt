# Each category is a folder with <name>.cc or <name>.prm tests and their
# <name>.output files, picked up by deal.II's DEAL_II_PICKUP_TESTS().
file(GLOB _categories RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_category ${_categories})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_category}
     AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_category}/CMakeLists.txt)
    add_subdirectory(${_category})
  endif()
endforeach()
