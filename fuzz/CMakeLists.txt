# libFuzzer harnesses: configure with CC=clang -DVXT_FUZZ=ON (scripts/test.sh does).
# The library's objects are compiled with the fuzzer's coverage and sanitizers
# in such a configure (CMakeLists.txt), so the harnesses link the usual vxt_static.
foreach(h fuzz_open fuzz_scene fuzz_nrrd fuzz_stream fuzz_part)
  add_executable(${h} ${h}.c)
  target_compile_options(${h} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
  target_link_options(${h} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${h} PRIVATE vxt_static)
  target_include_directories(${h} PRIVATE ${VXT_PRIVATE_INCLUDES}) # fuzz_open sets t->half, t->stored_only
endforeach()
