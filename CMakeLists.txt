cmake_minimum_required(VERSION 3.16)
project(vxt VERSION 1.4.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(VXT_WERROR "Treat warnings as errors" OFF)
option(VXT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VXT_SANITIZE_THREAD "Build with ThreadSanitizer" OFF)
option(VXT_BUILD_TESTS "Build the test suite" ON)
option(VXT_BUILD_TOOL "Build the vxt command-line tool" ON)
option(VXT_FUZZ "Build libFuzzer harnesses (needs clang)" OFF)
option(VXT_COVERAGE "Source-based coverage (clang), checksums accepted as in a fuzz build: fuzz/coverage.sh" OFF)

include(GNUInstallDirs)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)

add_compile_definitions(_POSIX_C_SOURCE=200809L _FILE_OFFSET_BITS=64)
set(VXT_WARNINGS -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wvla)
set(VXT_CXX_WARNINGS -Wall -Wextra)
if(VXT_WERROR)
  list(APPEND VXT_WARNINGS -Werror)
  list(APPEND VXT_CXX_WARNINGS -Werror)
endif()
if(VXT_SANITIZE)
  # float-cast-overflow: GCC's "undefined" leaves it out, and a double beyond a long's
  # range cast to long is what a fuzzed scene found (fuzz/regressions/scene-huge-radius-panels)
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
if(VXT_COVERAGE)
  add_compile_options(-fprofile-instr-generate -fcoverage-mapping)
  add_link_options(-fprofile-instr-generate)
endif()
if(VXT_SANITIZE_THREAD)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

set(VXT_SOURCES
  src/base/alloc.c src/base/random.c src/base/half.c src/codecs/filter.c src/base/faces.c src/base/param.c src/sources/scene.c src/sources/source.c
  src/bake/bake_options.c src/bake/bake.c src/bake/autores.c src/bake/heldout.c src/model/texture.c src/store/store.c src/query/lookup.c src/query/batch.c src/base/profile.c src/codecs/profile_codec.c src/kinds/kind_face.c src/kinds/face_bake.c src/kinds/kind_face_rules.c src/kinds/kind_pairs.c src/kinds/pairs_rules.c src/kinds/pairs_bake.c src/kinds/pairs_geometry.c src/kinds/pairs_half.c src/kinds/pairs_q8.c src/format/container_write.c src/codecs/reader.c src/format/container_read.c src/format/container_blocks.c src/format/container_index.c src/store/chunk_decode.c
  src/sources/volume.c src/sources/lit.c src/sources/volume_io.c src/sources/volume_nrrd.c src/codecs/quadtree.c src/codecs/quant.c src/codecs/codec.c src/codecs/codec_common.c src/codecs/codec_flat.c src/codecs/codec_quadtree.c src/codecs/codec_quant.c src/codecs/valuemap.c src/sources/noise.c src/bake/levels.c src/kinds/prefilter.c src/base/lines.c src/format/stream.c src/store/cache.c src/format/export.c src/bake/part.c src/bake/part_bake.c src/bake/part_merge.c src/bake/part_profiles.c src/bake/part_lit.c src/bake/part_lit_bake.c src/bake/part_cells.c src/model/grid3.c src/model/sketch.c src/model/light.c src/model/radiance.c src/model/radiance_quant.c src/model/emission.c src/model/emission_codes.c
  src/bake/grid3_fill.c src/bake/light_bake.c src/bake/sketch_bake.c src/bake/radiance_bake.c)

# OpenVDB import is optional: built when the library and headers are found.
set(VXT_OPENVDB AUTO CACHE STRING "Build the OpenVDB importer: AUTO, ON or OFF")
if(VXT_FUZZ) # the harnesses do not reach OpenVDB: the stub keeps the fuzz build C only
  set(VXT_OPENVDB OFF)
endif()
set(VXT_HAVE_OPENVDB OFF)
if(NOT VXT_OPENVDB STREQUAL "OFF")
  find_path(OPENVDB_INCLUDE_DIR openvdb/openvdb.h)
  find_library(OPENVDB_LIBRARY openvdb)
  find_library(TBB_LIBRARY tbb)
  find_library(IMATH_LIBRARY NAMES Imath Imath-3_1) # OpenVDB's half type
  find_path(BOOST_CONVERSION_DIR boost/numeric/conversion/conversion_traits.hpp) # OpenVDB's headers need it
  if(OPENVDB_INCLUDE_DIR AND OPENVDB_LIBRARY AND TBB_LIBRARY AND IMATH_LIBRARY AND BOOST_CONVERSION_DIR)
    enable_language(CXX)
    set(CMAKE_CXX_STANDARD 17)
    set(VXT_HAVE_OPENVDB ON)
    list(APPEND VXT_SOURCES src/sources/volume_vdb.cpp)
    # OpenVDB's header-defined statics (tree type names, registries) must stay
    # visible: hidden copies in our object crash openvdb::initialize().
    set_source_files_properties(src/sources/volume_vdb.cpp PROPERTIES COMPILE_OPTIONS -fvisibility=default)
    message(STATUS "OpenVDB importer: ${OPENVDB_LIBRARY}")
  elseif(VXT_OPENVDB STREQUAL "ON")
    message(FATAL_ERROR "VXT_OPENVDB=ON but OpenVDB (libopenvdb-dev, libboost-dev) was not found")
  endif()
endif()
if(NOT VXT_HAVE_OPENVDB)
  list(APPEND VXT_SOURCES src/sources/volume_vdb_none.c)
  message(STATUS "OpenVDB importer: not built")
endif()

# The sources compile once, into an object library that the static and shared
# libraries (and, in a fuzz configure, the harnesses) are made from.
add_library(vxt_objects OBJECT ${VXT_SOURCES})
target_include_directories(vxt_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# src/ by concern, lowest first (docs/source.md; scripts/call_cycles.py keeps the
# folders' calls and includes one way): a file includes a header by its name.
set(VXT_SRC_FOLDERS base sources codecs store kinds model query format bake)
set(VXT_PRIVATE_INCLUDES "")
foreach(d ${VXT_SRC_FOLDERS})
  list(APPEND VXT_PRIVATE_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/src/${d})
endforeach()
target_include_directories(vxt_objects PRIVATE ${VXT_PRIVATE_INCLUDES})
target_compile_options(vxt_objects PRIVATE "$<$<COMPILE_LANGUAGE:C>:${VXT_WARNINGS}>"
  "$<$<COMPILE_LANGUAGE:CXX>:${VXT_CXX_WARNINGS}>" -fvisibility=hidden
  # the quadtree codec predicts from its binary32 reconstruction: every
  # decoder must round it the same way, so no fused multiply-adds
  -ffp-contract=off)
target_link_libraries(vxt_objects PRIVATE ZLIB::ZLIB Threads::Threads)
if(WIN32)
  target_compile_definitions(vxt_objects PRIVATE VXT_SHARED_BUILD) # dllexport the API
endif()
if(VXT_COVERAGE) # the harnesses' inputs reach past the checksums, as under the fuzzer
  target_compile_definitions(vxt_objects PRIVATE FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
endif()
if(VXT_FUZZ) # libFuzzer coverage in every object; checksums accepted (reader.h)
  target_compile_options(vxt_objects PRIVATE -fsanitize=fuzzer-no-link,address,undefined
    -fno-sanitize-recover=all)
  target_compile_definitions(vxt_objects PRIVATE FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
endif()
if(VXT_HAVE_OPENVDB)
  target_include_directories(vxt_objects SYSTEM PRIVATE ${OPENVDB_INCLUDE_DIR})
endif()

function(vxt_library name kind)
  add_library(${name} ${kind} $<TARGET_OBJECTS:vxt_objects>)
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${name} PRIVATE ZLIB::ZLIB Threads::Threads m)
  set_target_properties(${name} PROPERTIES OUTPUT_NAME vxt PUBLIC_HEADER include/vxt.h)
  if(VXT_HAVE_OPENVDB)
    set_target_properties(${name} PROPERTIES LINKER_LANGUAGE CXX)
    # stdc++ named outright: a C-only consumer of the static library links
    # with the C driver, which does not add the C++ runtime by itself
    target_link_libraries(${name} PRIVATE ${OPENVDB_LIBRARY} ${TBB_LIBRARY} ${IMATH_LIBRARY} stdc++)
    target_compile_definitions(${name} PUBLIC VXT_HAVE_OPENVDB=1)
  endif()
endfunction()
vxt_library(vxt_static STATIC)
vxt_library(vxt_shared SHARED)
# The soname is the major version: a change abidiff calls incompatible
# (tests/abi_check.sh) bumps it (docs/library.md "ABI").
set_target_properties(vxt_shared PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR} EXPORT_NAME vxt)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  target_link_options(vxt_shared PRIVATE "-Wl,--version-script=${PROJECT_SOURCE_DIR}/cmake/vxt.map")
  set_target_properties(vxt_shared PROPERTIES LINK_DEPENDS "${PROJECT_SOURCE_DIR}/cmake/vxt.map")
endif()
set_target_properties(vxt_static PROPERTIES EXPORT_NAME vxt_static)
add_library(vxt::vxt ALIAS vxt_shared)
add_library(vxt::vxt_static ALIAS vxt_static)

# The tool and the bench write images through OpenEXRCore and libpng; the
# library needs neither.  A format whose library is missing is refused by name.
if(VXT_BUILD_TOOL)
  # OpenEXRCore from its header and library: OpenEXR's CMake package pulls in
  # Imath's, which on Debian bookworm references python3-imath files and prints
  # an error without them (the C core needs neither Imath nor C++).
  if(NOT TARGET OpenEXR::OpenEXRCore)
    find_path(OPENEXRCORE_INCLUDE_DIR openexr.h PATH_SUFFIXES OpenEXR)
    find_library(OPENEXRCORE_LIBRARY NAMES OpenEXRCore OpenEXRCore-3_1)
    if(OPENEXRCORE_INCLUDE_DIR AND OPENEXRCORE_LIBRARY)
      add_library(OpenEXR::OpenEXRCore UNKNOWN IMPORTED)
      set_target_properties(OpenEXR::OpenEXRCore PROPERTIES
        IMPORTED_LOCATION ${OPENEXRCORE_LIBRARY}
        INTERFACE_INCLUDE_DIRECTORIES ${OPENEXRCORE_INCLUDE_DIR})
    endif()
  endif()
  find_package(PNG QUIET)
  add_library(vxt_images STATIC tools/image.c tools/exr_tables.c)
  target_include_directories(vxt_images PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_options(vxt_images PRIVATE ${VXT_WARNINGS})
  target_link_libraries(vxt_images PUBLIC m)
  set(VXT_TOOL_FORMATS "")
  if(TARGET OpenEXR::OpenEXRCore)
    target_compile_definitions(vxt_images PRIVATE VXT_TOOL_EXR)
    target_link_libraries(vxt_images PUBLIC OpenEXR::OpenEXRCore)
    list(APPEND VXT_TOOL_FORMATS exr)
  endif()
  if(TARGET PNG::PNG)
    target_compile_definitions(vxt_images PRIVATE VXT_TOOL_PNG)
    target_link_libraries(vxt_images PUBLIC PNG::PNG)
    list(APPEND VXT_TOOL_FORMATS png)
  endif()
  message(STATUS "vxt tool image formats: ${VXT_TOOL_FORMATS} (of exr png)")
  add_executable(vxt_tool tools/vxt.c tools/usage.c tools/args.c tools/cmd_bake.c tools/cmd_info.c tools/cmd_trace.c
    tools/cmd_render.c tools/render_lit.c tools/cmd_eval.c tools/cmd_export.c tools/cmd_merge.c tools/stats.c tools/parallel.c)
  target_compile_options(vxt_tool PRIVATE ${VXT_WARNINGS})
  target_link_libraries(vxt_tool PRIVATE vxt_static vxt_images Threads::Threads m)
  set_target_properties(vxt_tool PROPERTIES OUTPUT_NAME vxt)
  install(TARGETS vxt_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

option(VXT_BUILD_BENCH "Build the benchmark program (run it with scripts/bench.sh)" ON)
if(VXT_BUILD_BENCH AND VXT_BUILD_TOOL) # the bench writes images through the tool's exporters
  add_executable(vxt_bench bench/bench.c bench/svg.c tools/stats.c)
  target_compile_options(vxt_bench PRIVATE ${VXT_WARNINGS})
  target_link_libraries(vxt_bench PRIVATE vxt_static vxt_images ZLIB::ZLIB Threads::Threads m)
  add_executable(vxt_bench_levels bench/levels.c tools/stats.c)
  target_compile_options(vxt_bench_levels PRIVATE ${VXT_WARNINGS})
  target_link_libraries(vxt_bench_levels PRIVATE vxt_static m)
  add_executable(vxt_lookup_speed bench/lookup_speed.c bench/peer_common.c bench/march_dense.c tools/stats.c)
  target_compile_options(vxt_lookup_speed PRIVATE ${VXT_WARNINGS})
  target_link_libraries(vxt_lookup_speed PRIVATE vxt_static m)
  add_executable(vxt_trace_count bench/trace_count.c)
  target_compile_options(vxt_trace_count PRIVATE ${VXT_WARNINGS})
  target_link_libraries(vxt_trace_count PRIVATE vxt_static m)
  add_executable(vxt_profiles bench/profiles.c)
  target_compile_options(vxt_profiles PRIVATE ${VXT_WARNINGS})
  target_link_libraries(vxt_profiles PRIVATE vxt_static m)
  add_executable(vxt_batch_time bench/batch_time.c tools/stats.c) # bench/python_batch.sh's C side
  target_compile_options(vxt_batch_time PRIVATE ${VXT_WARNINGS})
  target_include_directories(vxt_batch_time PRIVATE tools)
  target_link_libraries(vxt_batch_time PRIVATE vxt_static m)
  add_executable(vxt_segments bench/segments.c bench/svg.c)
  target_compile_options(vxt_segments PRIVATE ${VXT_WARNINGS})
  target_link_libraries(vxt_segments PRIVATE vxt_static m)
  add_executable(vxt_grid_march bench/grid_march.c tools/stats.c)
  target_compile_options(vxt_grid_march PRIVATE ${VXT_WARNINGS})
  target_link_libraries(vxt_grid_march PRIVATE vxt_static ZLIB::ZLIB m)
  # The peer benchmark: NanoVDB (Debian libnanovdb-dev, header-only) when found.
  set(VXT_NANOVDB AUTO CACHE STRING "Build the NanoVDB peer march in vxt_peer: AUTO, ON or OFF")
  set(VXT_PEER_SOURCES bench/peer.c bench/peer_common.c bench/march_dense.c tools/stats.c)
  if(NOT VXT_NANOVDB STREQUAL "OFF")
    find_path(NANOVDB_INCLUDE_DIR nanovdb/NanoVDB.h)
  endif()
  if(NANOVDB_INCLUDE_DIR AND NOT VXT_NANOVDB STREQUAL "OFF")
    enable_language(CXX)
    set(CMAKE_CXX_STANDARD 17)
    list(APPEND VXT_PEER_SOURCES bench/march_nanovdb.cc)
    message(STATUS "vxt_peer: with NanoVDB (${NANOVDB_INCLUDE_DIR})")
  elseif(VXT_NANOVDB STREQUAL "ON")
    message(FATAL_ERROR "VXT_NANOVDB=ON but nanovdb/NanoVDB.h (libnanovdb-dev) was not found")
  else()
    list(APPEND VXT_PEER_SOURCES bench/march_nanovdb_none.c)
    message(STATUS "vxt_peer: without NanoVDB")
  endif()
  # lit lookups against lit marches (bench/lit.sh)
  add_executable(vxt_lit_peer bench/lit_peer.c bench/peer_common.c bench/march_dense.c tools/stats.c)
  target_compile_options(vxt_lit_peer PRIVATE ${VXT_WARNINGS})
  target_link_libraries(vxt_lit_peer PRIVATE vxt_static Threads::Threads m)
  # what single scattering leaves out: a multiple-scattering path tracer (bench/ms_reference.sh)
  add_executable(vxt_ms_reference bench/ms_reference.c)
  target_compile_options(vxt_ms_reference PRIVATE ${VXT_WARNINGS})
  target_link_libraries(vxt_ms_reference PRIVATE vxt_static Threads::Threads m)
  add_executable(vxt_peer ${VXT_PEER_SOURCES})
  target_compile_options(vxt_peer PRIVATE "$<$<COMPILE_LANGUAGE:C>:${VXT_WARNINGS}>"
                                          "$<$<COMPILE_LANGUAGE:CXX>:${VXT_CXX_WARNINGS}>")
  target_link_libraries(vxt_peer PRIVATE vxt_static Threads::Threads m)
  if(NANOVDB_INCLUDE_DIR AND NOT VXT_NANOVDB STREQUAL "OFF")
    target_include_directories(vxt_peer PRIVATE ${NANOVDB_INCLUDE_DIR})
    set_target_properties(vxt_peer PROPERTIES LINKER_LANGUAGE CXX)
  endif()
  add_executable(vxt_stability bench/stability.c)
  target_compile_options(vxt_stability PRIVATE ${VXT_WARNINGS})
  target_link_libraries(vxt_stability PRIVATE vxt_static m)
  foreach(b vxt_bench vxt_stability)
    target_compile_definitions(${b} PRIVATE VXT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endforeach()
endif()

# The GPU path's host side (examples/gpu): a headless OpenGL 4.5 context
# through EGL, an export read with OpenEXRCore; the example renderer and the
# gpu_* tests use it.  Only libEGL is linked (GL entry points come from
# eglGetProcAddress); the GL headers give the types.
option(VXT_BUILD_GPU "Build the GPU example and tests (EGL, OpenGL 4.5 headers)" ON)
if(VXT_BUILD_GPU AND VXT_BUILD_TOOL AND TARGET OpenEXR::OpenEXRCore)
  find_path(VXT_EGL_INCLUDE_DIR EGL/egl.h)
  find_path(VXT_GLCOREARB_INCLUDE_DIR GL/glcorearb.h)
  find_library(VXT_EGL_LIBRARY EGL)
  if(VXT_EGL_INCLUDE_DIR AND VXT_GLCOREARB_INCLUDE_DIR AND VXT_EGL_LIBRARY)
    add_library(vxt_gpu_host STATIC examples/gpu/host.c)
    target_compile_options(vxt_gpu_host PRIVATE ${VXT_WARNINGS})
    target_include_directories(vxt_gpu_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/examples/gpu
      ${VXT_EGL_INCLUDE_DIR} ${VXT_GLCOREARB_INCLUDE_DIR})
    target_link_libraries(vxt_gpu_host PUBLIC ${VXT_EGL_LIBRARY} OpenEXR::OpenEXRCore)
    add_executable(vxt_gpu_render examples/gpu/render.c tools/stats.c)
    target_compile_options(vxt_gpu_render PRIVATE ${VXT_WARNINGS})
    target_compile_definitions(vxt_gpu_render PRIVATE VXT_SHADER_PATH="${PROJECT_SOURCE_DIR}/shaders/vxt.glsl")
    target_include_directories(vxt_gpu_render PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tools)
    target_link_libraries(vxt_gpu_render PRIVATE vxt_gpu_host vxt_static vxt_images m)
    message(STATUS "GPU path: EGL ${VXT_EGL_LIBRARY}")
  else()
    message(STATUS "GPU path: not built (no EGL/egl.h, GL/glcorearb.h or libEGL: install libegl-dev libgl-dev)")
  endif()
endif()

install(TARGETS vxt_static vxt_shared EXPORT vxtTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  PUBLIC_HEADER DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT vxtTargets NAMESPACE vxt:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vxt)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/vxtConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/vxtConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vxt)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/vxtConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vxtConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/vxtConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vxt)
# vxt.pc finds its prefix from where it is installed, for any libdir depth
# (lib, lib64, lib/x86_64-linux-gnu); Libs.private lists what a static link needs
file(RELATIVE_PATH VXT_PC_TO_PREFIX "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
string(REGEX REPLACE "/$" "" VXT_PC_TO_PREFIX "${VXT_PC_TO_PREFIX}")
set(VXT_PC_LIBS_PRIVATE "-lpthread -lm")
if(VXT_HAVE_OPENVDB)
  foreach(lib ${OPENVDB_LIBRARY} ${TBB_LIBRARY} ${IMATH_LIBRARY})
    get_filename_component(dir ${lib} DIRECTORY)
    get_filename_component(name ${lib} NAME_WE)
    string(REGEX REPLACE "^lib" "" name ${name})
    string(APPEND VXT_PC_LIBS_PRIVATE " -L${dir} -l${name}")
  endforeach()
  string(APPEND VXT_PC_LIBS_PRIVATE " -lstdc++")
endif()
configure_file(cmake/vxt.pc.in ${CMAKE_CURRENT_BINARY_DIR}/vxt.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vxt.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# The Python module (python/: vxt over the public C API, NumPy arrays in and
# out).  Debian's interpreter unless told otherwise: its python3-numpy and
# python3-dev are what scripts/deps.sh installs.  Not in sanitizer or fuzz
# builds (an interpreter without the sanitizer runtime cannot load it).
set(VXT_PYTHON AUTO CACHE STRING "Build the Python module under build/python: AUTO, ON or OFF")
set(VXT_HAVE_PYTHON 0)
if(NOT VXT_PYTHON STREQUAL "OFF" AND NOT VXT_SANITIZE AND NOT VXT_SANITIZE_THREAD AND NOT VXT_FUZZ
   AND NOT VXT_COVERAGE)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
  if(Python3_FOUND AND Python3_NumPy_FOUND)
    set(VXT_HAVE_PYTHON 1)
  endif()
endif()
if(VXT_HAVE_PYTHON)
  set(VXT_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
  python3_add_library(vxt_python MODULE WITH_SOABI python/_vxt.c)
  set_target_properties(vxt_python PROPERTIES OUTPUT_NAME _vxt LIBRARY_OUTPUT_DIRECTORY ${VXT_PYTHON_DIR}/vxt)
  target_compile_options(vxt_python PRIVATE ${VXT_WARNINGS})
  target_link_libraries(vxt_python PRIVATE vxt_static Python3::NumPy)
  add_custom_command(TARGET vxt_python POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${PROJECT_SOURCE_DIR}/python/vxt/__init__.py
      ${PROJECT_SOURCE_DIR}/python/vxt/_vxt.pyi ${VXT_PYTHON_DIR}/vxt/)
  set(VXT_PYTHON_INSTALL_DIR lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages
    CACHE STRING "Where `cmake --install` puts the vxt Python package, under the prefix")
  install(TARGETS vxt_python LIBRARY DESTINATION ${VXT_PYTHON_INSTALL_DIR}/vxt)
  install(FILES python/vxt/__init__.py python/vxt/_vxt.pyi DESTINATION ${VXT_PYTHON_INSTALL_DIR}/vxt)
  message(STATUS "Python module: ${VXT_PYTHON_DIR} (${Python3_EXECUTABLE}, NumPy ${Python3_NumPy_VERSION})")
elseif(VXT_PYTHON STREQUAL "ON")
  message(FATAL_ERROR "VXT_PYTHON=ON but Python 3 with its headers and NumPy was not found "
    "(install python3-dev python3-numpy)")
else()
  message(STATUS "Python module: not built")
endif()

if(VXT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VXT_FUZZ)
  add_subdirectory(fuzz)
endif()
