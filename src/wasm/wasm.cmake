# feedcov: the report page's predictor in WebAssembly. The library's own predictor files
# (and the few GSL files they call, from GSL's Debian source, fetched by tools/deps.sh
# --test) compiled with emscripten into predictor.wasm, which becomes a byte array of the
# report library (wasm_blob.c), embedded base64 into report.html. Without emcc or GSL's
# source the array is empty and the page has no interactive review (the tests that need
# it fail under CI). GPL-3.0-or-later.
find_program(FC_EMCC emcc)
# GSL's source tree of the installed version (roots/brent.c in it): tools/deps.sh --test
# unpacks it under /usr/local/src/feedcov.
file(GLOB _fc_gsl_trees /usr/local/src/feedcov/gsl-*/roots/brent.c)
set(_fc_gsl_default "")
if(_fc_gsl_trees)
  list(GET _fc_gsl_trees 0 _fc_gsl_first)
  get_filename_component(_fc_gsl_default "${_fc_gsl_first}" DIRECTORY)
  get_filename_component(_fc_gsl_default "${_fc_gsl_default}" DIRECTORY)
endif()
set(FC_GSL_SOURCE_DIR "${_fc_gsl_default}" CACHE PATH
    "GSL's source tree for the WebAssembly predictor (tools/deps.sh --test fetches it)")

set(FC_WASM_FILE ${PROJECT_BINARY_DIR}/predictor.wasm)
set(FC_WASM_BLOB ${PROJECT_BINARY_DIR}/wasm_blob.c)
set(FC_WASM_SOURCES
  ${PROJECT_SOURCE_DIR}/src/wasm/predictor.c
  ${PROJECT_SOURCE_DIR}/src/stats/figures.c
  ${PROJECT_SOURCE_DIR}/src/stats/fit_options.c
  ${PROJECT_SOURCE_DIR}/src/predict/feed.c
  ${PROJECT_SOURCE_DIR}/src/predict/laplace.c
  ${PROJECT_SOURCE_DIR}/src/predict/tilted.c
  ${PROJECT_SOURCE_DIR}/src/predict/predict.c
  ${PROJECT_SOURCE_DIR}/src/capacity/capacity.c
  ${PROJECT_SOURCE_DIR}/src/core/status.c
  ${PROJECT_SOURCE_DIR}/src/core/alloc.c)
set(FC_WASM_GSL_FILES roots/brent.c roots/fsolver.c roots/convergence.c err/error.c
    err/stream.c err/strerror.c cdf/gaussinv.c sys/infnan.c)
set(FC_HAVE_WASM 0)
if(FC_EMCC AND FC_GSL_SOURCE_DIR AND EXISTS ${FC_GSL_SOURCE_DIR}/roots/brent.c)
  set(FC_HAVE_WASM 1)
  set(_inc ${PROJECT_BINARY_DIR}/wasm-include)
  file(MAKE_DIRECTORY ${_inc})
  # GSL's installed headers (gsl/...) and a config.h for its sources, nothing else of
  # /usr/include: emscripten's libc headers stay its own.
  file(CREATE_LINK /usr/include/gsl ${_inc}/gsl SYMBOLIC)
  configure_file(${PROJECT_SOURCE_DIR}/src/wasm/gsl_config.h ${_inc}/config.h COPYONLY)
  set(_gsl "")
  foreach(f ${FC_WASM_GSL_FILES})
    list(APPEND _gsl ${FC_GSL_SOURCE_DIR}/${f})
  endforeach()
  set(_exports _fcw_alloc,_fcw_free,_fcw_message,_fcw_out_count,_fcw_capacity_offset,_fcw_capacity_key,_fcw_figures)
  add_custom_command(OUTPUT ${FC_WASM_FILE}
    COMMAND ${FC_EMCC} -O2 -std=c11 -ffp-contract=off
            -I${PROJECT_SOURCE_DIR}/include -I${PROJECT_BINARY_DIR}/include
            -I${PROJECT_SOURCE_DIR}/src/core -I${PROJECT_SOURCE_DIR}/src/predict
            -I${PROJECT_SOURCE_DIR}/src/stats -isystem ${_inc}
            ${FC_WASM_SOURCES} ${_gsl} -o ${FC_WASM_FILE} --no-entry -sSTANDALONE_WASM
            -sALLOW_MEMORY_GROWTH=1 -sEXPORTED_FUNCTIONS=${_exports}
    DEPENDS ${FC_WASM_SOURCES} ${PROJECT_SOURCE_DIR}/src/wasm/gsl_config.h
          ${PROJECT_SOURCE_DIR}/src/wasm/predictor.h
    COMMENT "emcc: the report page's predictor (predictor.wasm)" VERBATIM)
  set(_blob_input ${FC_WASM_FILE})
else()
  set(_blob_input "")
  message(STATUS "feedcov: no WebAssembly predictor (emcc: ${FC_EMCC}; GSL source: "
                 "'${FC_GSL_SOURCE_DIR}'): report.html without interactive review")
endif()
add_custom_command(OUTPUT ${FC_WASM_BLOB}
  COMMAND ${CMAKE_COMMAND} -DIN=${_blob_input} -DOUT=${FC_WASM_BLOB} -DNAME=fc_report_wasm
          -P ${PROJECT_SOURCE_DIR}/src/wasm/blob.cmake
  DEPENDS ${_blob_input} ${PROJECT_SOURCE_DIR}/src/wasm/blob.cmake VERBATIM)
# the review's script, the same way
set(FC_REVIEW_JS_BLOB ${PROJECT_BINARY_DIR}/review_js_blob.c)
add_custom_command(OUTPUT ${FC_REVIEW_JS_BLOB}
  COMMAND ${CMAKE_COMMAND} -DIN=${PROJECT_SOURCE_DIR}/src/report/review.js
          -DOUT=${FC_REVIEW_JS_BLOB} -DNAME=fc_report_review_js
          -P ${PROJECT_SOURCE_DIR}/src/wasm/blob.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/src/report/review.js ${PROJECT_SOURCE_DIR}/src/wasm/blob.cmake
  VERBATIM)
