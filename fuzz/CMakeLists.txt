# libFuzzer harnesses: configure with CC=clang -DVXT_FUZZ=ON (scripts/test.sh does).
set(fuzz_sources ${VXT_SOURCES})
# the harnesses do not reach OpenVDB: use the stub so the fuzz build needs no C++
list(FILTER fuzz_sources EXCLUDE REGEX "volume_vdb")
list(APPEND fuzz_sources src/volume_vdb_none.c)
list(TRANSFORM fuzz_sources PREPEND ${PROJECT_SOURCE_DIR}/)
add_library(vxt_fuzzlib STATIC ${fuzz_sources})
target_include_directories(vxt_fuzzlib PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_options(vxt_fuzzlib PRIVATE -fsanitize=fuzzer-no-link,address,undefined
  -fno-sanitize-recover=all)
target_compile_definitions(vxt_fuzzlib PRIVATE FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
target_link_libraries(vxt_fuzzlib PUBLIC ZLIB::ZLIB Threads::Threads m)
foreach(h fuzz_open fuzz_scene fuzz_nrrd fuzz_stream)
  add_executable(${h} ${h}.c)
  target_compile_options(${h} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
  target_link_options(${h} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${h} PRIVATE vxt_fuzzlib)
endforeach()
