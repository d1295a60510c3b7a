# feedcov: how much of a random feed can a sensor-based sorter see one particle at a time.
# Copyright (C) 2026 the feedcov authors. GPL-3.0-or-later (see LICENSE).
cmake_minimum_required(VERSION 3.18)
project(feedcov VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Free and sticking coverage of randomly fed particles (Wen, Lohlefink, Rem 2021)")

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FC_WERROR "Treat warnings as errors" OFF)
option(FC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FC_WITH_OPENCV "Build the image front end (feedcov measure) over OpenCV" ON)
option(FC_BUILD_TESTS "Build the test suite" ON)
option(BUILD_SHARED_LIBS "Build libfeedcov as a shared library" ON)
option(FC_FUZZ "Build the libFuzzer harnesses in tests/fuzz (needs clang)" OFF)

include(GNUInstallDirs)
# The installed program finds the installed library wherever the prefix is.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
find_package(PkgConfig REQUIRED)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
find_package(Threads REQUIRED)

set(FC_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wformat=2 -Wundef)
set(FC_C_WARNINGS ${FC_WARNINGS} -Wstrict-prototypes -Wmissing-prototypes)
if(FC_WERROR)
  list(APPEND FC_WARNINGS -Werror)
  list(APPEND FC_C_WARNINGS -Werror)
endif()
if(FC_FUZZ)
  # Coverage instrumentation for the library; the harnesses link libFuzzer itself.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  set(BUILD_SHARED_LIBS OFF)
endif()
if(FC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- the numerical library (C11, no OpenCV, no I/O in the numerical core) ----
# Compiled once into feedcov_objects; libfeedcov is made of those objects and exports the
# API of include/feedcov/*.h only (src/core/feedcov.map). Tests of internal functions link
# the objects, not the shared library.
add_library(feedcov_objects OBJECT
  # core: status and error messages, the one large-array allocator, the version
  src/core/status.c
  src/core/alloc.c
  src/core/version.c
  # predict: feeds and the coverage theory
  src/predict/feed.c
  src/predict/laplace.c
  src/predict/tilted.c
  src/predict/predict.c
  # stats: distribution fits, the bootstrap's resampler, k-sample tests
  src/stats/fit.c
  src/stats/fit_options.c
  src/stats/figures.c
  src/stats/gof.c
  src/stats/bootstrap.c
  src/stats/parallel.c
  src/stats/resample.c
  src/stats/ksample.c
  src/stats/sizes.c
  src/stats/sizes_boot.c
  src/stats/sieves.c
  # capacity: the feeder's rates
  src/capacity/capacity.c
  # belt: the belt monitor (Boolean-model omega, free particles, advice)
  src/belt/frame.c
  src/belt/pool.c
  src/belt/advice.c
  # simulate: exact overlaps and the drop simulator
  src/simulate/geometry.c
  src/simulate/simulate.c
  # io: particle tables, feed files, the outline format
  src/io/table.c
  src/io/particles.c
  src/io/feedfile.c
  src/io/outline.c
  src/io/edits.c
  src/io/edits_apply.c
)
set_target_properties(feedcov_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(feedcov_objects PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)
target_include_directories(feedcov_objects PRIVATE src/core src/predict src/stats src/simulate)
target_compile_options(feedcov_objects PRIVATE ${FC_C_WARNINGS})
# The simulator's numbers must not depend on the compiler's choice to fuse a * b + c.
set_source_files_properties(src/simulate/geometry.c src/simulate/simulate.c PROPERTIES
  COMPILE_OPTIONS -ffp-contract=off)
find_package(ZLIB REQUIRED) # zlib's crc32: the identity of an edited image (src/io/edits_apply.c)
target_link_libraries(feedcov_objects PUBLIC PkgConfig::GSL PkgConfig::CJSON ZLIB::ZLIB m
                                             Threads::Threads)

add_library(feedcov $<TARGET_OBJECTS:feedcov_objects>)
set_target_properties(feedcov PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)
target_include_directories(feedcov PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(feedcov PRIVATE PkgConfig::GSL PkgConfig::CJSON ZLIB::ZLIB m)
target_link_libraries(feedcov PUBLIC Threads::Threads)
if(BUILD_SHARED_LIBS AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  target_link_options(feedcov PRIVATE
    "LINKER:--version-script=${PROJECT_SOURCE_DIR}/src/core/feedcov.map")
  set_property(TARGET feedcov APPEND PROPERTY LINK_DEPENDS
    ${PROJECT_SOURCE_DIR}/src/core/feedcov.map)
endif()
configure_file(include/feedcov/version.h.in ${PROJECT_BINARY_DIR}/include/feedcov/version.h @ONLY)

# ---- the command-line program, a thin layer over the library ----
add_executable(feedcov_cli
  src/cli/main.c
  src/cli/cli.c
  src/cli/outputs.c
  src/cli/smallsample.c
  src/cli/cmd_predict.c
  src/cli/cmd_simulate.c
  src/cli/cmd_fit.c
  src/cli/json_out.c
  src/cli/plot_files.c
  src/cli/fmt.cpp
)
set_target_properties(feedcov_cli PROPERTIES OUTPUT_NAME feedcov)
target_compile_options(feedcov_cli PRIVATE $<$<COMPILE_LANGUAGE:C>:${FC_C_WARNINGS}>
                                           $<$<COMPILE_LANGUAGE:CXX>:${FC_WARNINGS}>)
target_link_libraries(feedcov_cli PRIVATE feedcov_report feedcov PkgConfig::GSL PkgConfig::CJSON m)

# ---- the report module: HTML pages and plots for the program (not part of libfeedcov) ----
# A static library linked into the program only: it depends on PLplot, libpng and cJSON,
# which libfeedcov's numerical API does not, and it exports nothing from libfeedcov.so.
# the review of report.html: feedcov's predictor in WebAssembly and the page's script
include(src/wasm/wasm.cmake)
add_library(feedcov_report STATIC
  src/report/report_html.c
  src/report/sizes_html.c
  src/report/review_html.c
  ${FC_WASM_BLOB}
  ${FC_REVIEW_JS_BLOB}
  src/report/compare_html.c
  src/report/plot.c
  src/report/patch_png.c
)
target_include_directories(feedcov_report PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src/report>)
target_compile_options(feedcov_report PRIVATE ${FC_C_WARNINGS})
target_link_libraries(feedcov_report PUBLIC feedcov PRIVATE PkgConfig::CJSON m)
# the patch picture of feedcov simulate --png: libpng
pkg_check_modules(PNG IMPORTED_TARGET libpng)
if(PNG_FOUND)
  target_compile_definitions(feedcov_report PRIVATE FC_HAVE_PNG=1)
  target_link_libraries(feedcov_report PRIVATE PkgConfig::PNG)
endif()
# the plots of fit, analyze and compare: PLplot (PNG through its cairo driver, SVG)
pkg_check_modules(PLPLOT IMPORTED_TARGET plplot)
if(PLPLOT_FOUND)
  target_compile_definitions(feedcov_report PRIVATE FC_HAVE_PLPLOT=1)
  target_compile_definitions(feedcov_cli PRIVATE FC_HAVE_PLPLOT=1) # plot_files.c: LSan hook
  target_link_libraries(feedcov_report PRIVATE PkgConfig::PLPLOT)
endif()

# The image front end, if present, is added by src/image/CMakeLists.txt.
if(FC_WITH_OPENCV AND EXISTS ${PROJECT_SOURCE_DIR}/src/image/CMakeLists.txt)
  add_subdirectory(src/image)
endif()
# feedcov analyze: measure + fit + predict into a report (needs the image front end).
if(TARGET feedcov_image)
  target_sources(feedcov_cli PRIVATE src/cli/cmd_analyze.c src/cli/cmd_compare.c src/cli/measure_run.c
                                     src/cli/image_opts.c src/cli/batch.c src/cli/sizes_out.c src/cli/compare_sizes.c
                                     src/cli/review.c)
endif()

# ---- install: program, library, headers, pkg-config file ----
install(TARGETS feedcov feedcov_cli
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/feedcov DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/include/feedcov/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/feedcov)
configure_file(tools/feedcov.pc.in ${PROJECT_BINARY_DIR}/feedcov.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/feedcov.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(FC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FC_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# ---- benchmarks (tools/, not tests) ----
add_executable(bench_predict tools/bench_predict.c)
target_compile_options(bench_predict PRIVATE ${FC_C_WARNINGS})
target_link_libraries(bench_predict PRIVATE feedcov PkgConfig::GSL m)

# ---- simulator benchmark (tools/bench_simulate.c; run tools/bench_simulate.sh) ----
add_executable(bench_simulate tools/bench_simulate.c)
target_compile_options(bench_simulate PRIVATE ${FC_C_WARNINGS})
target_link_libraries(bench_simulate PRIVATE feedcov PkgConfig::GSL m)
# what first touching memory costs here (the page-fault figures of the README)
add_executable(bench_faults tools/bench/bench_faults.c)
target_compile_options(bench_faults PRIVATE ${FC_C_WARNINGS})
