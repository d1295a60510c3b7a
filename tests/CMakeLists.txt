# feedcov tests: one executable per module, plus command-line tests.
function(fc_add_test name)
  add_executable(${name} ${name}.c)
  target_compile_options(${name} PRIVATE ${FC_C_WARNINGS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src/lib)
  target_link_libraries(${name} PRIVATE feedcov PkgConfig::GSL m)
  add_test(NAME ${name} COMMAND ${name})
endfunction()

# The simulator (issue 5): exact overlap tests, then simulation against the predictor.
fc_add_test(test_geometry)
fc_add_test(test_simulate)
