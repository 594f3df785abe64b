find_package(benchmark REQUIRED)
add_executable(cellplan_bench core_bench.cpp)
target_link_libraries(cellplan_bench PRIVATE cellplan_io benchmark::benchmark)
target_compile_definitions(cellplan_bench PRIVATE CELLPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
cellplan_warnings(cellplan_bench)

add_executable(cellplan_collision_bench collision_bench.cpp)
target_link_libraries(cellplan_collision_bench PRIVATE cellplan_io cellplan_collision benchmark::benchmark)
target_compile_definitions(cellplan_collision_bench PRIVATE CELLPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
cellplan_warnings(cellplan_collision_bench)

add_executable(compare_pick_place compare_pick_place.cpp)
target_link_libraries(compare_pick_place PRIVATE cellplan_io cellplan_pipeline)
target_compile_definitions(compare_pick_place PRIVATE CELLPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
cellplan_warnings(compare_pick_place)

add_executable(scaling_study scaling_study.cpp)
target_link_libraries(scaling_study PRIVATE cellplan_io cellplan_collision)
target_compile_definitions(scaling_study PRIVATE CELLPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
cellplan_warnings(scaling_study)

add_executable(cellplan_symbolic_bench symbolic_bench.cpp)
target_link_libraries(cellplan_symbolic_bench PRIVATE cellplan_io cellplan_symbolic benchmark::benchmark)
target_compile_definitions(cellplan_symbolic_bench PRIVATE CELLPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
cellplan_warnings(cellplan_symbolic_bench)

add_executable(six_axis_study six_axis_study.cpp)
target_link_libraries(six_axis_study PRIVATE cellplan_io)
target_compile_definitions(six_axis_study PRIVATE CELLPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
cellplan_warnings(six_axis_study)

# Timing side by side. With CELLPLAN_PEERS_PREFIX set to where TOPP-RA, Ruckig and TOTG
# are installed (built from their public sources outside this repository; see
# docs/timing.md), the peers are compared too.
set(CELLPLAN_PEERS_PREFIX "" CACHE PATH "Install prefix of TOPP-RA, Ruckig and TOTG for bench/timing_compare")
add_executable(timing_compare timing_compare.cpp)
target_link_libraries(timing_compare PRIVATE cellplan_io cellplan_pipeline)
target_compile_definitions(timing_compare PRIVATE CELLPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
cellplan_warnings(timing_compare)
if(CELLPLAN_PEERS_PREFIX)
  find_package(toppra REQUIRED PATHS "${CELLPLAN_PEERS_PREFIX}" NO_DEFAULT_PATH)
  find_package(ruckig REQUIRED PATHS "${CELLPLAN_PEERS_PREFIX}" NO_DEFAULT_PATH)
  find_library(TOTG_LIBRARY totg PATHS "${CELLPLAN_PEERS_PREFIX}/lib" NO_DEFAULT_PATH REQUIRED)
  target_include_directories(timing_compare SYSTEM PRIVATE "${CELLPLAN_PEERS_PREFIX}/include/totg")
  target_link_libraries(timing_compare PRIVATE toppra::toppra ruckig::ruckig ${TOTG_LIBRARY})
  target_compile_definitions(timing_compare PRIVATE CELLPLAN_WITH_PEERS)
  set_target_properties(timing_compare PROPERTIES BUILD_RPATH "${CELLPLAN_PEERS_PREFIX}/lib")
endif()

# The cost of a layout sweep's variant per shipped cell (docs/sweep.md).
add_executable(sweep_sizing sweep_sizing.cpp)
target_link_libraries(sweep_sizing PRIVATE cellplan_sweep)
target_compile_definitions(sweep_sizing PRIVATE CELLPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
cellplan_warnings(sweep_sizing)

# Stages side by side with their peers (docs/benchmarks.md). opw_kinematics is compared
# when its include folder is given (fetched and kept outside this repository).
set(CELLPLAN_OPW_KINEMATICS_INCLUDE "" CACHE PATH "Include folder of opw_kinematics for bench/peers/peer_compare")
add_executable(peer_compare peers/peer_compare.cpp)
target_link_libraries(peer_compare PRIVATE cellplan_io)
cellplan_warnings(peer_compare)
if(CELLPLAN_OPW_KINEMATICS_INCLUDE)
  target_include_directories(peer_compare SYSTEM PRIVATE ${CELLPLAN_OPW_KINEMATICS_INCLUDE})
  target_compile_definitions(peer_compare PRIVATE CELLPLAN_WITH_OPW_KINEMATICS)
endif()

add_executable(redundancy_study redundancy_study.cpp)
target_link_libraries(redundancy_study PRIVATE cellplan_io cellplan_pipeline)
target_compile_definitions(redundancy_study PRIVATE CELLPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
cellplan_warnings(redundancy_study)

add_executable(real_meshes real_meshes.cpp)
target_link_libraries(real_meshes PRIVATE cellplan_io cellplan_pipeline)
target_compile_definitions(real_meshes PRIVATE CELLPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
cellplan_warnings(real_meshes)
