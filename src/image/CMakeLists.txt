# feedcov image front end: C++17 over OpenCV behind the C API of include/feedcov/image.h.
# The library uses OpenCV's core, imgproc, calib3d and aruco (the calibration targets) only. Files are read and written with libjpeg,
# libpng and libtiff directly: their messages are kept instead of printed, and OpenCV's
# imgcodecs, which loads about 120 more shared libraries at start-up, stays out of the
# program. The tools and tests below use imgcodecs (imread, imwrite, imdecode as
# the reference).
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d aruco imgcodecs)
set(FC_OPENCV_LIB opencv_core opencv_imgproc opencv_calib3d opencv_aruco)
find_package(JPEG REQUIRED)
find_package(PNG REQUIRED)
find_package(TIFF REQUIRED)
# zlib's crc32 for the PNG chunk check (decode.cpp)
find_package(ZLIB REQUIRED)

# The module's code, compiled once: into libfeedcov_image, which exports only the C API
# of include/feedcov/image.h (FC_IMAGE_API; everything else, the fc_img:: internals and
# the OpenCV and standard-library code instantiated here, is hidden), and linked directly
# into the tests, fuzzers and benchmarks that check the internal kernels and decoders.
add_library(feedcov_image_objects OBJECT
  api.cpp
  pipeline.cpp
  overlay.cpp
  codec/decode.cpp
  codec/jpeg_decode.cpp
  codec/jpeg_rst.cpp
  codec/png_codec.cpp
  codec/tiff_decode.cpp
  kernel/alloc.cpp
  kernel/chamfer3.cpp
  kernel/contours.cpp
  kernel/flood.cpp
  kernel/parallel.cpp
  kernel/phi_table.cpp
  kernel/stats.cpp
  segment/background.cpp
  segment/background_class.cpp
  segment/samples.cpp
  segment/noise.cpp
  segment/lighting.cpp
  segment/mask.cpp
  segment/weak.cpp
  segment/grow.cpp
  segment/pile.cpp
  segment/texture.cpp
  segment/blobs.cpp
  segment/split.cpp
  segment/shadow.cpp
  measure/part.cpp
  measure/edge_model.cpp
  measure/edge_trace.cpp
  measure/edge_select.cpp
  measure/corners.cpp
  measure/curvature.cpp
  measure/blurred_interior.cpp
  measure/hull.cpp
  measure/outline.cpp
  measure/convexity.cpp
  calib/chessboard.cpp
  calib/aruco.cpp
  calib/homography.cpp
  calib/board_mask.cpp
  calib/plane_measure.cpp
  calib/lens.cpp
  calib/camera_calibrate.cpp
  calib/camera_file.cpp
  belt_frame.cpp
  video.cpp
)
set_target_properties(feedcov_image_objects PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(feedcov_image_objects PRIVATE FC_IMAGE_BUILDING=1)
target_include_directories(feedcov_image_objects PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)
target_include_directories(feedcov_image_objects PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(feedcov_image_objects SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_options(feedcov_image_objects PRIVATE ${FC_WARNINGS})
# fc_error_set and fc_strerror come from the core library
target_link_libraries(feedcov_image_objects PUBLIC feedcov ${FC_OPENCV_LIB} JPEG::JPEG PNG::PNG
  TIFF::TIFF ZLIB::ZLIB Threads::Threads PkgConfig::CJSON)
# feedcov belt --video: frames from video files with OpenCV's videoio, where installed
# (libopencv-videoio-dev), in the module libfeedcov_video that video.cpp loads with dlopen
# when a video is opened (videoio links about 200 libraries, whose loading would slow every
# start of the program); without it fc_image_video_open says FC_EUNSUPPORTED.
target_link_libraries(feedcov_image_objects PUBLIC ${CMAKE_DL_LIBS})
find_package(OpenCV QUIET COMPONENTS videoio)
if(OpenCV_videoio_FOUND OR TARGET opencv_videoio)
  add_library(feedcov_video MODULE video_module.cpp)
  set_target_properties(feedcov_video PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_include_directories(feedcov_video SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_include_directories(feedcov_video PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(feedcov_video PRIVATE ${FC_WARNINGS})
  target_link_libraries(feedcov_video PRIVATE opencv_videoio opencv_core)
  install(TARGETS feedcov_video LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()

add_library(feedcov_image $<TARGET_OBJECTS:feedcov_image_objects>)
set_target_properties(feedcov_image PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)
target_include_directories(feedcov_image PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(feedcov_image PUBLIC feedcov PRIVATE ${FC_OPENCV_LIB} JPEG::JPEG PNG::PNG
  TIFF::TIFF ZLIB::ZLIB Threads::Threads PkgConfig::CJSON)
target_link_libraries(feedcov_image PRIVATE ${CMAKE_DL_LIBS})
if(BUILD_SHARED_LIBS AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  target_link_options(feedcov_image PRIVATE
    "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/feedcov_image.map")
  set_property(TARGET feedcov_image APPEND PROPERTY LINK_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/feedcov_image.map)
endif()

# feedcov measure and belt, added to the program defined at the top level
target_sources(feedcov_cli PRIVATE ${PROJECT_SOURCE_DIR}/src/cli/cmd_measure.c
                                   ${PROJECT_SOURCE_DIR}/src/cli/cmd_belt.c
                                   ${PROJECT_SOURCE_DIR}/src/cli/cmd_calibrate.c
                                   ${PROJECT_SOURCE_DIR}/src/report/belt_html.c)
target_include_directories(feedcov_cli PRIVATE ${PROJECT_SOURCE_DIR}/src/report)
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

# tools (not installed): photo-like scenes (texture, shading, shadows, camera) with exact truth
add_executable(feedcov_photo ${PROJECT_SOURCE_DIR}/tools/synth/photo.cpp)
target_include_directories(feedcov_photo SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_options(feedcov_photo PRIVATE ${FC_WARNINGS})
target_link_libraries(feedcov_photo PRIVATE ${OpenCV_LIBS})

# tools (not installed): photos of a tray at a tilt with chessboards, exact truth in mm
add_executable(feedcov_tilt ${PROJECT_SOURCE_DIR}/tools/synth/tilt.cpp)
target_include_directories(feedcov_tilt SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_options(feedcov_tilt PRIVATE ${FC_WARNINGS})
target_link_libraries(feedcov_tilt PRIVATE ${OpenCV_LIBS})

# tools (not installed): belt frames deposited by the simulator, with exact truth (feedcov belt)
add_executable(feedcov_belt_synth ${PROJECT_SOURCE_DIR}/tools/synth/belt.cpp)
target_include_directories(feedcov_belt_synth SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_options(feedcov_belt_synth PRIVATE ${FC_WARNINGS})
target_link_libraries(feedcov_belt_synth PRIVATE feedcov ${OpenCV_LIBS})

# tools (not installed): OpenCV's own decoding time, the speed reference
add_executable(feedcov_bench_imread ${PROJECT_SOURCE_DIR}/tools/bench/bench_imread.cpp)
target_include_directories(feedcov_bench_imread SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_options(feedcov_bench_imread PRIVATE ${FC_WARNINGS})
target_link_libraries(feedcov_bench_imread PRIVATE ${OpenCV_LIBS})

# tools (not installed): what jpeg_skip_scanlines costs against decoding (the split decoder)
add_executable(feedcov_bench_jpeg_skip ${PROJECT_SOURCE_DIR}/tools/bench/bench_jpeg_skip.cpp)
target_compile_options(feedcov_bench_jpeg_skip PRIVATE ${FC_WARNINGS})
target_link_libraries(feedcov_bench_jpeg_skip PRIVATE JPEG::JPEG)

# tools (not installed): the per-particle distance transforms against OpenCV's, timed
add_executable(feedcov_bench_kernels ${PROJECT_SOURCE_DIR}/tools/bench/bench_kernels.cpp)
target_include_directories(feedcov_bench_kernels PRIVATE ${PROJECT_SOURCE_DIR}/src/image)
target_include_directories(feedcov_bench_kernels SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_options(feedcov_bench_kernels PRIVATE ${FC_WARNINGS})
target_link_libraries(feedcov_bench_kernels PRIVATE feedcov_image_objects opencv_core opencv_imgproc)
