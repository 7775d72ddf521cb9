set(VXT_TESTS test_scene test_param test_bake test_container test_trace test_corrupt test_vectors
  test_volume test_quadtree test_stream test_levels test_lazy test_interp test_autores test_lines test_pairs test_nrrd test_export test_parts test_segments test_codec test_sketch test_half test_resident test_random test_radiance test_emission)
foreach(t ${VXT_TESTS})
  add_executable(${t} ${t}.c)
  target_compile_options(${t} PRIVATE ${VXT_WARNINGS})
  target_compile_definitions(${t} PRIVATE VXT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VXT_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  target_link_libraries(${t} PRIVATE vxt_static m Threads::Threads ZLIB::ZLIB)
  # white-box tests include the library's own headers (test_segments forges
  # range-coded profile chunks with src/codecs/rangecoder.h)
  target_include_directories(${t} PRIVATE ${VXT_PRIVATE_INCLUDES})
  if(VXT_SANITIZE OR VXT_SANITIZE_THREAD) # exhaustive sweeps sampled (test_corrupt, test_stream)
    target_compile_definitions(${t} PRIVATE VXT_SANITIZED)
  endif()
  # one ctest entry per TEST_CASE("name", ...) in the source (a failure names
  # the case), or the whole program where it has none
  file(STRINGS ${t}.c case_lines REGEX "TEST_CASE\\(\"[a-z0-9_]+\"")
  if(case_lines)
    foreach(line ${case_lines})
      string(REGEX REPLACE ".*TEST_CASE\\(\"([a-z0-9_]+)\".*" "\\1" case "${line}")
      add_test(NAME ${t}.${case} COMMAND ${t} ${case})
    endforeach()
  else()
    add_test(NAME ${t} COMMAND ${t})
  endif()
endforeach()
# a program built against the frozen 1.0 header, run with the shared library
# as it is now (tests/abi/consumer.c); the exported symbols and the layouts
# against the stored baseline (tests/abi_check.sh, abidiff)
add_executable(abi_consumer abi/consumer.c)
target_compile_options(abi_consumer PRIVATE ${VXT_WARNINGS})
target_include_directories(abi_consumer BEFORE PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/abi/include)
target_link_libraries(abi_consumer PRIVATE vxt_shared m)
add_test(NAME abi_consumer COMMAND abi_consumer)
if(NOT VXT_SANITIZE AND NOT VXT_SANITIZE_THREAD AND NOT VXT_COVERAGE)
  add_test(NAME abi_check COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/abi_check.sh $<TARGET_FILE:vxt_shared>
    ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION} ${CMAKE_CURRENT_BINARY_DIR}/abi-work)
endif()
# the WebGL2 viewer in headless Chromium (SwiftShader): its view against vxt render,
# its single-precision shader against vxt_trace on 100 000 lines and a grazing set
if(VXT_HAVE_PYTHON AND VXT_BUILD_TOOL)
  add_test(NAME webgl_viewer COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/webgl_viewer.py
    $<TARGET_FILE:vxt_tool> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/webgl-work)
  set_tests_properties(webgl_viewer PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
endif()
# the Python module's pytest suite, against the tool on the same files and rays
if(VXT_HAVE_PYTHON AND VXT_BUILD_TOOL)
  add_test(NAME python COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
    ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(python PROPERTIES ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;VXT_TOOL=$<TARGET_FILE:vxt_tool>;VXT_SOURCE_DIR=${PROJECT_SOURCE_DIR};VXT_WORK=${CMAKE_CURRENT_BINARY_DIR}/python-work")
endif()
# second readers written from the spec alone (tests/spec_reader/): codecs 2 and 3
# (format-spec 6.2-6.3) and codec 5 with every predictor (6.4-6.5), on the vectors
# (NumPy's float32 for binary32: the interpreter the module is built for)
if(VXT_HAVE_PYTHON)
  foreach(v quadtree-t quadtree-tau)
    add_test(NAME spec_reader.${v} COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/spec_reader/quadtree.py
      ${PROJECT_SOURCE_DIR}/format-spec/vectors/${v}.vxt)
  endforeach()
  foreach(v pairs-rc pairs-tau-w4 pairs-p0 pairs-p1 pairs-p2 pairs-p4 pairs-p5 pairs-p6 pairs-p8 pairs-p10 pairs-p11
            pairs-p12 pairs-p13 pairs-p14 pairs-p15 pairs-p16)
    add_test(NAME spec_reader.${v} COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/spec_reader/codec5.py
      ${PROJECT_SOURCE_DIR}/format-spec/vectors/${v}.vxt)
  endforeach()
  # emission encoding 3 (16.4) against the same bake's float32 values (encoding 1)
  add_test(NAME spec_reader.emission COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/spec_reader/emission.py
    ${PROJECT_SOURCE_DIR}/format-spec/vectors/pairs-emission-codes.vxt
    ${PROJECT_SOURCE_DIR}/format-spec/vectors/pairs-emission.vxt)
  add_test(NAME spec_reader.emission_color COMMAND ${Python3_EXECUTABLE}
    ${PROJECT_SOURCE_DIR}/tests/spec_reader/emission.py
    ${PROJECT_SOURCE_DIR}/format-spec/vectors/pairs-emission-color.vxt
    ${PROJECT_SOURCE_DIR}/format-spec/vectors/pairs-emission.vxt)
endif()
# writes format-spec/vectors; run by hand (see format-spec/vectors/README.md)
add_executable(make_vectors make_vectors.c)
target_compile_options(make_vectors PRIVATE ${VXT_WARNINGS})
target_include_directories(make_vectors PRIVATE ${VXT_PRIVATE_INCLUDES})
target_compile_definitions(make_vectors PRIVATE VXT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(make_vectors PRIVATE vxt_static m)
if(VXT_BUILD_TOOL)
  # a separate project against the installed package (needs the whole build;
  # not in sanitizer builds, whose libraries need the sanitizer runtime to link)
  if(NOT VXT_SANITIZE AND NOT VXT_SANITIZE_THREAD)
    add_test(NAME consumer COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/consumer.sh ${PROJECT_BINARY_DIR}
      ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/consumer-work $<TARGET_FILE:vxt_tool>)
  endif()
  add_test(NAME cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli.sh $<TARGET_FILE:vxt_tool>
    ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli-work)
  add_test(NAME render_threads COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/render_threads.sh $<TARGET_FILE:vxt_tool>
    ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/render-threads-work)
endif()
# the GPU path against the CPU decoder (gpu_* cases; 77 = skipped, which
# test_gpu turns into a failure under CI=true).  Not under the sanitizers:
# their runtimes report Mesa's own allocations, not ours.
if(NOT VXT_SANITIZE AND NOT VXT_SANITIZE_THREAD AND VXT_BUILD_TOOL)
  if(TARGET vxt_gpu_host)
    add_executable(test_gpu test_gpu.c)
    target_compile_options(test_gpu PRIVATE ${VXT_WARNINGS})
    target_compile_definitions(test_gpu PRIVATE VXT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      VXT_SHADER_PATH="${PROJECT_SOURCE_DIR}/shaders/vxt.glsl" VXT_TOOL_PATH="$<TARGET_FILE:vxt_tool>"
      VXT_ES_SHADER_PATH="${PROJECT_SOURCE_DIR}/shaders/vxt_pairs_es.glsl")
    target_link_libraries(test_gpu PRIVATE vxt_gpu_host vxt_static m Threads::Threads ZLIB::ZLIB)
    add_dependencies(test_gpu vxt_tool)
    file(STRINGS test_gpu.c gpu_lines REGEX "^    \\{\"gpu_[a-z0-9_]+\"")
    foreach(line ${gpu_lines})
      string(REGEX REPLACE ".*\"(gpu_[a-z0-9_]+)\".*" "\\1" case "${line}")
      add_test(NAME ${case} COMMAND test_gpu ${case})
      set_tests_properties(${case} PROPERTIES SKIP_RETURN_CODE 77)
    endforeach()
    # the example program renders the demo cloud from an export
    add_test(NAME gpu_example_render COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/gpu_example.sh $<TARGET_FILE:vxt_tool>
      $<TARGET_FILE:vxt_gpu_render> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/gpu-example-work)
    set_tests_properties(gpu_example_render PROPERTIES SKIP_RETURN_CODE 77)
  else()
    add_test(NAME gpu_unavailable COMMAND sh -c
      "echo 'gpu_*: SKIP: built without EGL and OpenGL headers (libegl-dev libgl-dev) or OpenEXRCore'; case \"$CI\" in ''|0|false) exit 77;; esac; exit 1")
    set_tests_properties(gpu_unavailable PROPERTIES SKIP_RETURN_CODE 77)
  endif()
endif()
# bakes in parts on a real single-node Slurm (scripts/slurm), compared with a
# local bake byte for byte; 77 = skipped (no Slurm, not root), a failure under CI=true
if(NOT VXT_SANITIZE AND NOT VXT_SANITIZE_THREAD AND VXT_BUILD_TOOL)
  add_test(NAME farm_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/farm.sh $<TARGET_FILE:vxt_tool>
    ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/farm-work)
  set_tests_properties(farm_slurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
# the OpenVDB importer against OpenVDB's own sampler, on grids OpenVDB's Python
# module writes (Debian's python3-openvdb is for /usr/bin/python3)
if(VXT_HAVE_OPENVDB)
  add_executable(test_vdb_sampler test_vdb_sampler.cpp)
  target_compile_options(test_vdb_sampler PRIVATE ${VXT_CXX_WARNINGS})
  target_compile_definitions(test_vdb_sampler PRIVATE VXT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(test_vdb_sampler SYSTEM PRIVATE ${OPENVDB_INCLUDE_DIR})
  target_link_libraries(test_vdb_sampler PRIVATE vxt_static ${OPENVDB_LIBRARY} ${TBB_LIBRARY} ${IMATH_LIBRARY})
  add_test(NAME test_vdb_sampler COMMAND test_vdb_sampler ${CMAKE_CURRENT_BINARY_DIR} /usr/bin/python3)
  # lit volumes against OpenVDB's renderer (Debian libopenvdb-tools) on the
  # Disney cloud's .vdb; images compared with OpenImageIO's Python module
  find_program(VXT_VDB_RENDER vdb_render)
  if(VXT_VDB_RENDER AND VXT_BUILD_TOOL)
    add_test(NAME vdb_render_lit COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/vdb_render_lit.sh $<TARGET_FILE:vxt_tool>
                                         ${CMAKE_CURRENT_BINARY_DIR}/vdb-lit-work)
  endif()
endif()
# the fuzz harnesses replayed over the vectors and saved regressions, under any compiler
foreach(h open scene nrrd stream part)
  add_executable(fuzz_replay_${h} ${PROJECT_SOURCE_DIR}/fuzz/fuzz_${h}.c ${PROJECT_SOURCE_DIR}/fuzz/replay_main.c)
  target_compile_options(fuzz_replay_${h} PRIVATE ${VXT_WARNINGS})
  target_link_libraries(fuzz_replay_${h} PRIVATE vxt_static m)
  target_include_directories(fuzz_replay_${h} PRIVATE ${VXT_PRIVATE_INCLUDES})
endforeach()
add_test(NAME fuzz_replay_open COMMAND fuzz_replay_open ${PROJECT_SOURCE_DIR}/format-spec/vectors
  ${PROJECT_SOURCE_DIR}/fuzz/seeds/open ${PROJECT_SOURCE_DIR}/fuzz/regressions)
add_test(NAME fuzz_replay_scene COMMAND fuzz_replay_scene ${PROJECT_SOURCE_DIR}/examples ${PROJECT_SOURCE_DIR}/fuzz/seeds/scene
  ${PROJECT_SOURCE_DIR}/fuzz/regressions)
add_test(NAME fuzz_replay_nrrd COMMAND fuzz_replay_nrrd ${PROJECT_SOURCE_DIR}/fuzz/seeds/nrrd
  ${PROJECT_SOURCE_DIR}/fuzz/regressions)
add_test(NAME fuzz_replay_part COMMAND fuzz_replay_part ${PROJECT_SOURCE_DIR}/fuzz/seeds/part
  ${PROJECT_SOURCE_DIR}/fuzz/regressions)
add_test(NAME fuzz_replay_stream COMMAND fuzz_replay_stream ${PROJECT_SOURCE_DIR}/format-spec/vectors
  ${PROJECT_SOURCE_DIR}/fuzz/regressions)
# no cycle of calls (library, tool) or includes (src/, tools/): scripts/call_cycles.py
find_program(VXT_PYTHON3 python3)
if(VXT_PYTHON3)
  add_test(NAME call_cycles COMMAND ${VXT_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/call_cycles.py ${PROJECT_BINARY_DIR})
  # docs/library.md's function table names every function of the header
  add_test(NAME api_table COMMAND ${VXT_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/api_table.py ${PROJECT_SOURCE_DIR})
  # docs/source.md names every file of src/ and tools/
  add_test(NAME source_map COMMAND ${VXT_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/source_map.py ${PROJECT_SOURCE_DIR})
  if(VXT_BUILD_TOOL) # every flag a verb parses in its --help and docs/tool.md, and no other
    add_test(NAME help_flags COMMAND ${VXT_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/help_flags.py
      $<TARGET_FILE:vxt_tool> ${PROJECT_SOURCE_DIR})
  endif()
endif()
