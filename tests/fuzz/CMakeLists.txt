# libFuzzer harnesses (clang only): configure a separate build with
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCELLPLAN_FUZZ=ON
# Every cellplan target is then instrumented (-fsanitize=fuzzer-no-link,address,undefined)
# and these link libFuzzer. scripts/fuzz.sh runs them with the seed corpora.
foreach(h fuzz_cell_loader fuzz_urdf_loader fuzz_mesh_loader fuzz_export)
  add_executable(${h} ${h}.cpp)
  target_link_libraries(${h} PRIVATE cellplan_io)
  target_compile_definitions(${h} PRIVATE CELLPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${h} PRIVATE -fsanitize=fuzzer)
  target_link_options(${h} PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(fuzz_sweep_file fuzz_sweep_file.cpp)
target_link_libraries(fuzz_sweep_file PRIVATE cellplan_sweep)
target_compile_definitions(fuzz_sweep_file PRIVATE CELLPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(fuzz_sweep_file PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_sweep_file PRIVATE -fsanitize=fuzzer)
