# libFuzzer harnesses (clang only): configure with -DFC_FUZZ=ON and CC=clang.
foreach(name fuzz_csv fuzz_feed_json fuzz_shapes)
  add_executable(${name} ${name}.c)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE feedcov PkgConfig::GSL m)
endforeach()
