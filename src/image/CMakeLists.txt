# feedcov image front end: C++17 over OpenCV behind the C API of include/feedcov/image.h.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
# libjpeg directly (jpeg_decode.cpp): its messages kept instead of printed
find_package(JPEG REQUIRED)
# zlib's crc32 for the PNG chunk check (decode.cpp)
find_package(ZLIB REQUIRED)

add_library(feedcov_image
  alloc.cpp
  decode.cpp
  jpeg_decode.cpp
  jpeg_rst.cpp
  measure.cpp
)
set_target_properties(feedcov_image PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)
target_include_directories(feedcov_image PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(feedcov_image SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_options(feedcov_image PRIVATE ${FC_WARNINGS})
# fc_error_set and fc_strerror come from the core library
target_link_libraries(feedcov_image PUBLIC feedcov PRIVATE ${OpenCV_LIBS} JPEG::JPEG ZLIB::ZLIB Threads::Threads)

# feedcov measure, added to the program defined at the top level
target_sources(feedcov_cli PRIVATE ${PROJECT_SOURCE_DIR}/src/cli/cmd_measure.c)
target_compile_definitions(feedcov_cli PRIVATE FC_HAVE_IMAGE=1)
target_link_libraries(feedcov_cli PRIVATE feedcov_image)
set_target_properties(feedcov_cli PROPERTIES LINKER_LANGUAGE CXX)

install(TARGETS feedcov_image
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})

# tools (not installed): the synthetic scene generator
add_executable(feedcov_synth ${PROJECT_SOURCE_DIR}/tools/synth/synth.cpp)
target_include_directories(feedcov_synth SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_options(feedcov_synth PRIVATE ${FC_WARNINGS})
target_link_libraries(feedcov_synth PRIVATE ${OpenCV_LIBS})

# tools (not installed): OpenCV's own decoding time, the speed reference
add_executable(feedcov_bench_imread ${PROJECT_SOURCE_DIR}/tools/bench/bench_imread.cpp)
target_include_directories(feedcov_bench_imread SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_options(feedcov_bench_imread PRIVATE ${FC_WARNINGS})
target_link_libraries(feedcov_bench_imread PRIVATE ${OpenCV_LIBS})
