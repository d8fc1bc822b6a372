# The fixtures write run folders with the run's own frame writer (perigran_sim, sim/io/frame_writer.h).
# Render tests. LP_NUM_THREADS is set so llvmpipe's rasterisation (and thus timing) does not
# depend on the machine's core count; rendering is deterministic either way.
include(GoogleTest)
set(PERIGRAN_RENDER_TEST_ENV LP_NUM_THREADS=1)

# GL-free: camera, colour, cutaway, occlusion, selection, options, 2-D images, frame files.
add_executable(render_tests
  camera_test.cpp
  colour_test.cpp
  cutaway_test.cpp
  ambient_occlusion_test.cpp
  occlusion_cull_test.cpp
  frame_selection_test.cpp
  image_2d_test.cpp
  frame_reader_test.cpp
  paraview_view_test.cpp)
target_link_libraries(render_tests PRIVATE perigran_render perigran_sim GTest::gtest_main)
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${PERIGRAN_RENDER_TEST_ENV}")

# Through OSMesa: id-pass semantics, empty scene, size limits, golden images.
add_executable(render_gl_tests id_pass_test.cpp golden_test.cpp)
target_link_libraries(render_gl_tests PRIVATE perigran_render perigran_sim GTest::gtest_main)
target_compile_definitions(render_gl_tests PRIVATE PERIGRAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(render_gl_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${PERIGRAN_RENDER_TEST_ENV}")

# The commands end to end (needs the perigran executable).
if(TARGET perigran)
  add_executable(render_cli_tests render_cli_test.cpp)
  target_link_libraries(render_cli_tests PRIVATE perigran_render perigran_sim GTest::gtest_main)
  target_compile_definitions(render_cli_tests PRIVATE PERIGRAN_EXECUTABLE="$<TARGET_FILE:perigran>"
    PERIGRAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(render_cli_tests perigran)
  gtest_discover_tests(render_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${PERIGRAN_RENDER_TEST_ENV}")

  # libGL must never share the process with libOSMesa (nothing perigran loads may bring it), and
  # perigran itself links no X library. FFmpeg's libavcodec brings libX11 through libva-x11 (a
  # library only: nothing opens a display), so X11 is checked among perigran's own dependencies.
  add_test(NAME render_links_no_libGL
    COMMAND sh -c "! ldd '$<TARGET_FILE:perigran>' | grep -E 'libGL\\.so|libGLX' && ! readelf -d '$<TARGET_FILE:perigran>' | grep NEEDED | grep -E 'libX11|libGL'")
endif()

# Benchmark: frames/s at 800×800 for the paper's scene (not a test; run it by hand).
if(benchmark_FOUND)
  add_executable(render_benchmark render_benchmark.cpp)
  target_link_libraries(render_benchmark PRIVATE perigran_render perigran_sim benchmark::benchmark)
endif()
