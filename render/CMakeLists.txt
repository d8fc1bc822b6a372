# perigran_render: off-screen sphere renderer (OSMesa, GL 3.3 core), PNG I/O, frame reading.
# Links libOSMesa only: no libGL, no X. VTK is used for its XML readers/writers alone.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(OSMESA QUIET IMPORTED_TARGET osmesa)
endif()
# libOSMesa is opened with dlopen at the first render (gl_context_osmesa.cpp), so only its
# header is needed at build time; the library must be installed to render.
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h HINTS ${OSMESA_INCLUDE_DIRS} REQUIRED)
find_library(OSMESA_LIBRARY NAMES OSMesa REQUIRED) # present, so rendering works once built
add_library(perigran_osmesa INTERFACE)
target_include_directories(perigran_osmesa INTERFACE ${OSMESA_INCLUDE_DIR})
target_link_libraries(perigran_osmesa INTERFACE ${CMAKE_DL_LIBS})
set(PERIGRAN_OSMESA_TARGET perigran_osmesa)
find_package(PNG REQUIRED) # reading
# Writing PNGs: libdeflate (Debian's libdeflate-dev) compresses twice as fast as zlib.
find_path(LIBDEFLATE_INCLUDE_DIR libdeflate.h REQUIRED)
find_library(LIBDEFLATE_LIBRARY NAMES deflate REQUIRED)

add_library(perigran_render STATIC
  ambient_occlusion.cpp
  bitmap_font.cpp
  frame_reader.cpp
  gl_context_osmesa.cpp
  gl_functions.cpp
  png_io.cpp
  sphere_instances.cpp
  sphere_renderer.cpp
  annotations.cpp
  montage.cpp
  image_compare.cpp
  render_job.cpp
  movie_writer.cpp
  occlusion_cull.cpp
  compare_job.cpp
  paraview_view.cpp)
target_include_directories(perigran_render PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                          $<INSTALL_INTERFACE:include/perigran>)
# paraview_view.py is kept as a real Python file and embedded as a string at configure time
# (re-run when it changes): render/paraview_view_script.h in the build tree.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS paraview_view.py)
file(READ paraview_view.py PERIGRAN_VIEW_SCRIPT)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/generated/render/paraview_view_script.h
  "// Generated from render/paraview_view.py by render/CMakeLists.txt.\n#pragma once\n"
  "inline constexpr const char* kParaviewViewScript = R\"PERIGRAN_PY(${PERIGRAN_VIEW_SCRIPT})PERIGRAN_PY\";\n")
target_include_directories(perigran_render PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_features(perigran_render PUBLIC cxx_std_20)
target_link_libraries(perigran_render
  PUBLIC VTK::CommonCore VTK::CommonDataModel VTK::IOXML
  PRIVATE ${PERIGRAN_OSMESA_TARGET} PNG::PNG ${LIBDEFLATE_LIBRARY})
target_include_directories(perigran_render PRIVATE ${LIBDEFLATE_INCLUDE_DIR})

# Movies (render --movie) through FFmpeg's libraries, when their development files are there.
if(PkgConfig_FOUND)
  pkg_check_modules(LIBAV QUIET IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
endif()
set(PERIGRAN_MOVIES ${LIBAV_FOUND} PARENT_SCOPE) # for perigranConfig.cmake
if(LIBAV_FOUND)
  target_link_libraries(perigran_render PRIVATE PkgConfig::LIBAV)
  target_compile_definitions(perigran_render PRIVATE PERIGRAN_HAVE_MOVIES)
else()
  message(STATUS "perigran: FFmpeg's libav* not found: render --movie is off (Debian: libavcodec-dev libavformat-dev libswscale-dev)")
endif()
