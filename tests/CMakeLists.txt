# feedcov tests: one executable per module, plus command-line tests.
function(fc_add_test name)
  add_executable(${name} ${name}.c)
  target_compile_options(${name} PRIVATE ${FC_C_WARNINGS})
  target_link_libraries(${name} PRIVATE feedcov PkgConfig::GSL m)
  add_test(NAME ${name} COMMAND ${name})
endfunction()
# Tests of internal functions (declared in the private headers of src/core, src/predict,
# src/simulate, src/stats; not exported by libfeedcov): linked with the library's objects.
function(fc_add_internal_test name)
  add_executable(${name} ${name}.c)
  target_compile_options(${name} PRIVATE ${FC_C_WARNINGS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src/core
                             ${PROJECT_SOURCE_DIR}/src/predict ${PROJECT_SOURCE_DIR}/src/simulate
                             ${PROJECT_SOURCE_DIR}/src/stats)
  target_link_libraries(${name} PRIVATE feedcov_objects)
  add_test(NAME ${name} COMMAND ${name})
endfunction()
fc_add_test(test_predict)
# Size distributions as sieves report them (issue 19): D10/D50/D90, Q0/Q2/Q3, sieves.
fc_add_test(test_sizes)
# The size member of the public options structs (core: src/core/options.h).
fc_add_test(test_options)
# The CLI's number formatting, against snprintf.
add_executable(test_fmt test_fmt.c ${PROJECT_SOURCE_DIR}/src/cli/fmt.cpp)
target_compile_options(test_fmt PRIVATE $<$<COMPILE_LANGUAGE:C>:${FC_C_WARNINGS}>
                                        $<$<COMPILE_LANGUAGE:CXX>:${FC_WARNINGS}>)
target_include_directories(test_fmt PRIVATE ${PROJECT_SOURCE_DIR}/src/cli)
target_link_libraries(test_fmt PRIVATE PkgConfig::GSL m)
add_test(NAME test_fmt COMMAND test_fmt)
fc_add_internal_test(test_lognormal)
# The CSV reader (issue 7): NUL bytes, line ends, blocks, the line limit.
fc_add_test(test_table)
# edits.json, the review's corrections (issue 22): parsed, matched, applied.
fc_add_test(test_edits)

# The simulator (issue 5): exact overlap tests, then simulation against the predictor.
fc_add_test(test_geometry)
fc_add_test(test_simulate)
add_test(NAME cli_simulate COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/simulate.sh
         $<TARGET_FILE:feedcov_cli> ${CMAKE_CURRENT_BINARY_DIR}/cli_simulate)
fc_add_test(test_empirical)
# The belt monitor (issue 21): omega, its sampling error against a Monte Carlo, the advice.
fc_add_test(test_belt)
add_test(NAME test_empirical_10M COMMAND test_empirical --big)
set_tests_properties(test_empirical_10M PROPERTIES LABELS slow)

# The image front end (issue 3): synthetic scenes with exact truth, real files, the CLI.
if(TARGET feedcov_image)
  add_executable(test_image test_image.c)
  target_compile_options(test_image PRIVATE ${FC_C_WARNINGS})
  target_compile_definitions(test_image PRIVATE FC_TEST_DATA="${PROJECT_SOURCE_DIR}/data/images")
  find_package(JPEG REQUIRED) # to write the chroma test's JPEGs
  target_link_libraries(test_image PRIVATE feedcov_image JPEG::JPEG m)
  set_target_properties(test_image PROPERTIES LINKER_LANGUAGE CXX)
  add_test(NAME test_image COMMAND test_image ${CMAKE_CURRENT_BINARY_DIR})
  # the segmentation stages that photos need
  add_executable(test_segment test_segment.c)
  target_compile_options(test_segment PRIVATE ${FC_C_WARNINGS})
  target_link_libraries(test_segment PRIVATE feedcov_image PkgConfig::GSL m)
  set_target_properties(test_segment PROPERTIES LINKER_LANGUAGE CXX)
  add_test(NAME test_segment COMMAND test_segment)
  # two images measured at once from two threads, and one image on 1 and 3 threads
  find_package(Threads REQUIRED)
  add_executable(test_threads test_threads.c)
  target_compile_options(test_threads PRIVATE ${FC_C_WARNINGS})
  target_link_libraries(test_threads PRIVATE feedcov_image Threads::Threads m)
  set_target_properties(test_threads PROPERTIES LINKER_LANGUAGE CXX)
  add_test(NAME test_threads COMMAND test_threads)
  # the banded decoding of JPEGs with restart markers, pixel for pixel against imdecode
  find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d aruco imgcodecs)
  add_executable(test_jpeg test_jpeg.cpp)
  target_compile_options(test_jpeg PRIVATE ${FC_WARNINGS})
  target_include_directories(test_jpeg PRIVATE ${PROJECT_SOURCE_DIR}/src/image)
  target_include_directories(test_jpeg SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(test_jpeg PRIVATE feedcov_image_objects ${OpenCV_LIBS})
  add_test(NAME test_jpeg COMMAND test_jpeg ${PROJECT_SOURCE_DIR}/data/images)
  # the module's own PNG reader and writer and CMYK JPEGs, against imdecode
  find_package(PNG REQUIRED)
  find_package(JPEG REQUIRED)
  find_package(ZLIB REQUIRED)
  add_executable(test_codecs test_codecs.cpp)
  target_compile_options(test_codecs PRIVATE ${FC_WARNINGS})
  target_include_directories(test_codecs PRIVATE ${PROJECT_SOURCE_DIR}/src/image)
  target_include_directories(test_codecs SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(test_codecs PRIVATE feedcov_image_objects ${OpenCV_LIBS} PNG::PNG JPEG::JPEG ZLIB::ZLIB)
  add_test(NAME test_codecs COMMAND test_codecs ${PROJECT_SOURCE_DIR}/data/images)
  # the module's own TIFF reader against imdecode, on files written by libtiff
  find_package(TIFF REQUIRED)
  add_executable(test_tiff test_tiff.cpp)
  target_compile_options(test_tiff PRIVATE ${FC_WARNINGS})
  target_include_directories(test_tiff PRIVATE ${PROJECT_SOURCE_DIR}/src/image)
  target_include_directories(test_tiff SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(test_tiff PRIVATE feedcov_image_objects ${OpenCV_LIBS} TIFF::TIFF)
  add_test(NAME test_tiff COMMAND test_tiff ${PROJECT_SOURCE_DIR}/data/images)
  # the module's own kernels (distance transforms, banded contour tracing) against OpenCV's
  add_executable(test_kernels test_kernels.cpp)
  target_compile_options(test_kernels PRIVATE ${FC_WARNINGS})
  target_include_directories(test_kernels PRIVATE ${PROJECT_SOURCE_DIR}/src/image)
  target_include_directories(test_kernels SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(test_kernels PRIVATE feedcov_image_objects ${OpenCV_LIBS})
  add_test(NAME test_kernels COMMAND test_kernels)
  # physical units from the photo (issue 19): tilted photos with chessboards, exact truth
  add_executable(test_calib test_calib.cpp)
  target_compile_options(test_calib PRIVATE ${FC_WARNINGS})
  target_include_directories(test_calib PRIVATE ${PROJECT_SOURCE_DIR}/tools/synth)
  target_include_directories(test_calib SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(test_calib PRIVATE feedcov_image ${OpenCV_LIBS})
  add_test(NAME test_calib COMMAND test_calib)
  add_executable(test_aruco test_aruco.cpp)
  target_compile_options(test_aruco PRIVATE ${FC_WARNINGS})
  target_include_directories(test_aruco PRIVATE ${PROJECT_SOURCE_DIR}/tools/synth)
  target_include_directories(test_aruco SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(test_aruco PRIVATE feedcov_image ${OpenCV_LIBS})
  add_test(NAME test_aruco COMMAND test_aruco)
  add_executable(test_lens test_lens.cpp)
  target_compile_options(test_lens PRIVATE ${FC_WARNINGS})
  target_include_directories(test_lens PRIVATE ${PROJECT_SOURCE_DIR}/tools/synth)
  target_include_directories(test_lens SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(test_lens PRIVATE feedcov_image ${OpenCV_LIBS})
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/test_lens_work)
  add_test(NAME test_lens COMMAND test_lens ${CMAKE_CURRENT_BINARY_DIR}/test_lens_work)
  add_test(NAME cli_calib COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/calib.sh
           $<TARGET_FILE:feedcov_cli> $<TARGET_FILE:feedcov_tilt> ${CMAKE_CURRENT_BINARY_DIR}/cli_calib)
  add_test(NAME cli_sizes COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/sizes.sh
           $<TARGET_FILE:feedcov_cli> $<TARGET_FILE:feedcov_tilt> ${CMAKE_CURRENT_BINARY_DIR}/cli_sizes)
  add_test(NAME cli_lens COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/lens.sh
           $<TARGET_FILE:feedcov_cli> $<TARGET_FILE:feedcov_tilt> ${CMAKE_CURRENT_BINARY_DIR}/cli_lens)
  add_test(NAME cli_measure COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/measure.sh
           $<TARGET_FILE:feedcov_cli> $<TARGET_FILE:feedcov_synth>
           ${PROJECT_SOURCE_DIR}/data/images ${CMAKE_CURRENT_BINARY_DIR}/cli_measure)
  add_test(NAME cli_pile COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/pile.sh
           $<TARGET_FILE:feedcov_cli> ${PROJECT_SOURCE_DIR}/data/images
           ${PROJECT_SOURCE_DIR}/tools ${CMAKE_CURRENT_BINARY_DIR}/cli_pile)
endif()
add_test(NAME cli_predict COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/predict.sh $<TARGET_FILE:feedcov_cli>
         ${PROJECT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR}/cli_predict)
if(NOT FC_SANITIZE) # the example program is not built with the sanitizers' runtime
  add_test(NAME cli_install COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/install.sh ${PROJECT_BINARY_DIR}
           ${CMAKE_CURRENT_BINARY_DIR}/cli_install ${CMAKE_C_COMPILER})
endif()

# Distribution fitting (issue 4): fits, intervals' coverage, goodness of fit, the CLI.
fc_add_test(test_fit)
add_test(NAME test_fit_bootstrap COMMAND test_fit --slow)
set_tests_properties(test_fit_bootstrap PROPERTIES LABELS slow)
# The library never lets GSL call the error handler: 50,001 particles, no handler set off.
fc_add_test(test_gsl_handler)
# libfeedcov.so exports the API of include/feedcov/*.h and nothing else.
if(BUILD_SHARED_LIBS AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_test(NAME lib_exports COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/exports.sh
           $<TARGET_FILE:feedcov> ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include)
endif()
add_test(NAME cli_fit COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/fit.sh $<TARGET_FILE:feedcov_cli>
         ${CMAKE_CURRENT_BINARY_DIR}/cli_fit)

# feedcov analyze (issue 6): the report folder, shards, bad input; the page in Chromium.
if(TARGET feedcov_image)
  add_test(NAME cli_analyze COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/analyze.sh
           $<TARGET_FILE:feedcov_cli> ${PROJECT_SOURCE_DIR}/data/images
           ${CMAKE_CURRENT_BINARY_DIR}/cli_analyze ${PROJECT_SOURCE_DIR}/data/images)
  # The report page's WebAssembly predictor against the native library (issue 22).
  add_executable(native_figures wasm/native_figures.c ${PROJECT_SOURCE_DIR}/src/wasm/predictor.c)
  target_compile_options(native_figures PRIVATE ${FC_C_WARNINGS})
  target_include_directories(native_figures PRIVATE ${PROJECT_SOURCE_DIR}/src/wasm)
  target_link_libraries(native_figures PRIVATE feedcov PkgConfig::GSL m)
  # (a build without emcc: no module, even if an earlier configuration left one)
  if(FC_HAVE_WASM)
    set(_fc_wasm_test_file ${FC_WASM_FILE})
  else()
    set(_fc_wasm_test_file none)
  endif()
  add_test(NAME cli_wasm COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/wasm.sh $<TARGET_FILE:feedcov_cli>
           $<TARGET_FILE:native_figures> ${_fc_wasm_test_file} ${PROJECT_SOURCE_DIR}/data/images
           ${CMAKE_CURRENT_BINARY_DIR}/cli_wasm)
  set_tests_properties(cli_wasm PROPERTIES SKIP_RETURN_CODE 77)
  # --edits of measure and analyze: applied, recorded, refused (issue 22).
  add_test(NAME cli_edits COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/edits.sh
           $<TARGET_FILE:feedcov_cli> ${PROJECT_SOURCE_DIR}/data/images
           ${CMAKE_CURRENT_BINARY_DIR}/cli_edits)
  set_tests_properties(cli_edits PROPERTIES SKIP_RETURN_CODE 77)
  # The review of report.html in Chromium, driven by puppeteer-core; analyze --edits gives
  # the figures the page showed (issue 22).
  add_test(NAME cli_review_browser COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/review_browser.sh
           $<TARGET_FILE:feedcov_cli> ${PROJECT_SOURCE_DIR}/data/images
           ${CMAKE_CURRENT_BINARY_DIR}/cli_review_browser $<TARGET_FILE:native_figures>)
  set_tests_properties(cli_review_browser PROPERTIES SKIP_RETURN_CODE 77)
  add_test(NAME cli_report_browser COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/report_browser.sh
           $<TARGET_FILE:feedcov_cli> ${PROJECT_SOURCE_DIR}/data/images
           ${CMAKE_CURRENT_BINARY_DIR}/cli_report_browser)
  set_tests_properties(cli_report_browser PROPERTIES SKIP_RETURN_CODE 77)
endif()

# Determinism (issue 7): byte-identical outputs across runs and thread counts.
set(FC_SYNTH_FILE "")
if(TARGET feedcov_synth)
  set(FC_SYNTH_FILE $<TARGET_FILE:feedcov_synth>)
endif()
add_test(NAME cli_determinism COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/determinism.sh
         $<TARGET_FILE:feedcov_cli> ${PROJECT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR}/cli_determinism
         ${FC_SYNTH_FILE})

# Bad input across every command (issue 7): exact exit codes and one-line messages, nothing
# left behind, 10 million rows in bounded memory, SIGINT and SIGTERM in mid-run.
if(TARGET feedcov_image)
  if(FC_SANITIZE)
    set(FC_BADINPUT_SANITIZED 1)
  else()
    set(FC_BADINPUT_SANITIZED 0)
  endif()
  # feedcov belt on rendered belt frames against their exact truth (issue 21)
  add_test(NAME cli_belt COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/belt.sh $<TARGET_FILE:feedcov_cli>
           $<TARGET_FILE:feedcov_belt_synth> ${CMAKE_CURRENT_BINARY_DIR}/cli_belt)
  add_test(NAME cli_badinput COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/badinput.sh
           $<TARGET_FILE:feedcov_cli> ${PROJECT_SOURCE_DIR}/data
           ${CMAKE_CURRENT_BINARY_DIR}/cli_badinput ${FC_BADINPUT_SANITIZED})
  # outputs onto each other or onto an input: refused before any work, nothing touched
  add_test(NAME cli_outputs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/outputs.sh
           $<TARGET_FILE:feedcov_cli> ${PROJECT_SOURCE_DIR}/data/images
           ${CMAKE_CURRENT_BINARY_DIR}/cli_outputs)
endif()

# Golden outputs of predict, fit, simulate, measure, analyze and compare (tests/cli/golden/;
# how to regenerate them is in tests/cli/golden.sh).
if(TARGET feedcov_image)
  if(PLPLOT_FOUND AND PNG_FOUND)
    set(FC_GOLDEN_PLOTS 1)
  else()
    set(FC_GOLDEN_PLOTS 0)
  endif()
  add_test(NAME cli_golden COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/golden.sh
           $<TARGET_FILE:feedcov_cli> ${PROJECT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR}/cli_golden
           ${FC_GOLDEN_PLOTS})
endif()
