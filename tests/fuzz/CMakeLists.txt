# libFuzzer harnesses (clang only): configure with -DFC_FUZZ=ON and CC=clang CXX=clang++.
# The parsers and the predictor:
foreach(name fuzz_csv fuzz_feed_json fuzz_shapes fuzz_mixture fuzz_sieves fuzz_edits)
  add_executable(${name} ${name}.c)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE feedcov PkgConfig::GSL m)
endforeach()

# The command line: predict, fit and simulate run in-process on the program's own sources
# (without main.c; without PLplot, so fit --plots is "not in this build").
add_executable(fuzz_cli fuzz_cli.c
  ${PROJECT_SOURCE_DIR}/src/cli/cli.c
  ${PROJECT_SOURCE_DIR}/src/cli/outputs.c
  ${PROJECT_SOURCE_DIR}/src/cli/smallsample.c
  ${PROJECT_SOURCE_DIR}/src/cli/cmd_predict.c
  ${PROJECT_SOURCE_DIR}/src/cli/cmd_simulate.c
  ${PROJECT_SOURCE_DIR}/src/cli/cmd_fit.c
  ${PROJECT_SOURCE_DIR}/src/cli/json_out.c
  ${PROJECT_SOURCE_DIR}/src/cli/plot_files.c
  ${PROJECT_SOURCE_DIR}/src/report/patch_png.c
  ${PROJECT_SOURCE_DIR}/src/report/plot.c)
target_include_directories(fuzz_cli PRIVATE ${PROJECT_SOURCE_DIR}/src/cli ${PROJECT_SOURCE_DIR}/src/report)
target_compile_options(fuzz_cli PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_cli PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_cli PRIVATE feedcov PkgConfig::GSL PkgConfig::CJSON m)
if(PNG_FOUND)
  target_compile_definitions(fuzz_cli PRIVATE FC_HAVE_PNG=1)
  target_link_libraries(fuzz_cli PRIVATE PkgConfig::PNG)
endif()

# The image front end (a build with -DFC_WITH_OPENCV=ON): views and files.
if(TARGET feedcov_image)
  foreach(name fuzz_image fuzz_image_file fuzz_camera_json)
    add_executable(${name} ${name}.c)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${name} PRIVATE feedcov_image m)
    set_target_properties(${name} PROPERTIES LINKER_LANGUAGE CXX)
  endforeach()
  # the image options of measure, analyze and belt (src/cli/image_opts.c)
  add_executable(fuzz_image_opts fuzz_image_opts.c ${PROJECT_SOURCE_DIR}/src/cli/image_opts.c
    ${PROJECT_SOURCE_DIR}/src/cli/cli.c ${PROJECT_SOURCE_DIR}/src/cli/outputs.c)
  target_include_directories(fuzz_image_opts PRIVATE ${PROJECT_SOURCE_DIR}/src/cli)
  target_compile_options(fuzz_image_opts PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_image_opts PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_image_opts PRIVATE feedcov_image feedcov PkgConfig::GSL m)
  set_target_properties(fuzz_image_opts PROPERTIES LINKER_LANGUAGE CXX)
  # the module's own kernels (banded contour tracing, fused distance transforms) against
  # OpenCV's: uses the module's internal C++ functions
  find_package(OpenCV REQUIRED COMPONENTS core imgproc)
  add_executable(fuzz_kernels fuzz_kernels.cpp)
  target_include_directories(fuzz_kernels PRIVATE ${PROJECT_SOURCE_DIR}/src/image)
  target_include_directories(fuzz_kernels SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_options(fuzz_kernels PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_kernels PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_kernels PRIVATE feedcov_image_objects opencv_core opencv_imgproc)
endif()
