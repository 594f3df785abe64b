cmake_minimum_required(VERSION 3.22)
project(cellplan VERSION 0.1.0 LANGUAGES CXX)

option(CELLPLAN_BUILD_TESTS "Build the GoogleTest suites" ON)
option(CELLPLAN_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(CELLPLAN_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(CELLPLAN_FUZZ "Build the libFuzzer harnesses (clang; instruments every target)" OFF)

option(CELLPLAN_PYTHON "Build the Python module (pybind11)" ON)
if(CELLPLAN_SANITIZE OR CELLPLAN_FUZZ)
  # An instrumented extension cannot be loaded into an uninstrumented Python.
  set(CELLPLAN_PYTHON OFF)
endif()
# The static libraries go into the Python module and into programs built against the
# installed package: position-independent code throughout.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)
# qhull (Debian's libqhull-dev): the reentrant C library, for the convex covers.
find_library(QHULL_R_LIBRARY NAMES qhull_r REQUIRED)
find_path(QHULL_R_INCLUDE_DIR libqhull_r/libqhull_r.h REQUIRED)

# Warnings on our own targets only.
function(cellplan_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)
  if(CELLPLAN_SANITIZE)
    target_compile_options(${target} PUBLIC -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
    # Under ASan Eigen stops trusting glibc's malloc alignment and offsets its pointers;
    # its allocator instantiated in our code would then be interposed into Debian's OMPL,
    # which frees with plain free(). glibc on x86-64 aligns to 16 bytes, Eigen's default.
    target_compile_definitions(${target} PUBLIC EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
  if(CELLPLAN_FUZZ AND NOT CELLPLAN_SANITIZE)
    target_compile_options(${target} PUBLIC -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
endfunction()

# The sanitizer build with CELLPLAN_FUZZ as well (clang; what scripts/test.sh builds): one
# build for the sanitized test suite and the fuzz harnesses. Coverage feedback only where
# the harnesses' inputs are parsed (the loaders, the sweep file), so the rest of the suite
# does not pay for it; a standalone CELLPLAN_FUZZ build instruments every target.
function(cellplan_fuzz_coverage target)
  if(CELLPLAN_FUZZ AND CELLPLAN_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()

# ---- core: Eigen only (model, kinematics, ELMO, MINPATH) -------------------
add_library(cellplan_core
  src/core/error.cpp
  src/core/joint_limits.cpp
  src/core/robot_model.cpp
  src/core/forward_kinematics.cpp
  src/core/support_points.cpp
  src/core/triangle_mesh.cpp
  src/core/ik_all_solutions.cpp
  src/core/ik_solver.cpp
  src/core/configuration_graph.cpp
  src/core/polynomial.cpp
  src/core/trajectory.cpp
  src/core/time_scaling.cpp
  src/core/joint_path.cpp
  src/core/path_dynamics.cpp
  src/core/time_optimal.cpp
  src/core/timing.cpp
  src/core/elmo.cpp
  src/core/holding.cpp
  src/core/feasible_graph.cpp
  src/core/curve_deviation.cpp
  src/core/insertion.cpp
  src/core/candidates.cpp
  src/core/motion_check.cpp
  src/core/diagnosis.cpp
  src/core/plan_dynamics.cpp
  src/core/delivery_check.cpp
  src/core/dynamics.cpp
  src/core/parallel.cpp
  src/core/planner.cpp
  src/core/workspace.cpp
  src/core/opw_kinematics.cpp
  src/core/ur_kinematics.cpp
  src/generated/registry.cpp
  src/generated/paper_arm.cpp
)
add_library(cellplan::core ALIAS cellplan_core)
target_compile_features(cellplan_core PUBLIC cxx_std_17)
target_include_directories(cellplan_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
find_package(Threads REQUIRED)
target_link_libraries(cellplan_core PUBLIC Eigen3::Eigen Threads::Threads)
# The closed-form IK never reads errno: without it the compiler keeps sqrt inline and
# merges sin and cos of one angle into sincos (glibc's sincos gives the bits of sin and
# cos: checked over 2·10⁷ angles; the shipped cells plan bit for bit as before).
set_source_files_properties(src/core/opw_kinematics.cpp src/core/ur_kinematics.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
cellplan_warnings(cellplan_core)

# ---- io: URDF (urdfdom), cell files (yaml-cpp), outputs --------------------
# The web pages are web code under src/report/ (linted by the ReportWebLint test),
# embedded in the library at build time with their stylesheets and scripts inline:
# generated/NAME.cpp defines cellplan::detail::SYMBOL from src/report/PAGE.
function(cellplan_embed_page name page symbol)
  set(files ${ARGN})
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/${name}.cpp
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
    COMMAND ${CMAKE_COMMAND} -DPAGE=${CMAKE_CURRENT_SOURCE_DIR}/src/report/${page}
            -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/generated/${name}.cpp -DSYMBOL=${symbol}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_page.cmake
    DEPENDS ${files} cmake/embed_page.cmake
    COMMENT "Embedding src/report/${page}")
endfunction()
cellplan_embed_page(report_page report.html kReportHtml src/report/report.html src/report/report.css
  src/report/error_capture.js src/report/report.js)

add_library(cellplan_io
  src/io/urdf_loader.cpp
  src/io/srdf.cpp
  src/io/xacro.cpp
  src/io/robot_dynamics_file.cpp
  src/io/subprocess.cpp
  src/io/opw_parameters_file.cpp
  src/io/cell_loader.cpp
  src/io/json.cpp
  src/io/plan_output.cpp
  src/io/output_records.cpp
  src/io/atomic_file.cpp
  src/io/disk_cache.cpp
  src/io/output_folder.cpp
  src/io/resource_limits.cpp
  src/io/mesh_loader.cpp
  src/io/check_report.cpp
  src/io/fingerprint.cpp
  src/io/bench_report.cpp
  src/io/report.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/report_page.cpp
  src/io/controller_export.cpp
)
add_library(cellplan::io ALIAS cellplan_io)
target_compile_features(cellplan_io PUBLIC cxx_std_17)
target_include_directories(cellplan_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_include_directories(cellplan_io PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(cellplan_io PUBLIC cellplan_core nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp ${urdfdom_LIBRARIES} PkgConfig::TINYXML assimp::assimp)
# The xacro expander (scripts/xacro, its npm packages installed there by scripts/setup.sh);
# CELLPLAN_XACRO_SCRIPT in the environment names another copy.
target_compile_definitions(cellplan_io PRIVATE CELLPLAN_VERSION="${PROJECT_VERSION}"
  CELLPLAN_XACRO_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/scripts/xacro/expand.mjs")
cellplan_warnings(cellplan_io)
cellplan_fuzz_coverage(cellplan_io)

# ---- collision: FCL ------------------------------------------------------
add_library(cellplan_collision
  src/collision/collision_scene.cpp
  src/collision/convex_cover.cpp
  src/collision/convex_distance.cpp
)
add_library(cellplan::collision ALIAS cellplan_collision)
target_compile_features(cellplan_collision PUBLIC cxx_std_17)
target_include_directories(cellplan_collision PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(cellplan_collision PUBLIC cellplan_core PRIVATE fcl cellplan_io ${QHULL_R_LIBRARY})
cellplan_warnings(cellplan_collision)

# ---- support curves: OMPL ------------------------------------------------
add_library(cellplan_curves
  src/curves/support_curve_proposal.cpp
  src/curves/joint_roadmap.cpp
)
add_library(cellplan::curves ALIAS cellplan_curves)
target_compile_features(cellplan_curves PUBLIC cxx_std_17)
target_include_directories(cellplan_curves PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_include_directories(cellplan_curves SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(cellplan_curves PUBLIC cellplan_core PRIVATE ${OMPL_LIBRARIES})
cellplan_warnings(cellplan_curves)

# ---- symbolic: GiNaC (LAGRANGE, formal-analytic) ---------------------------
add_library(cellplan_symbolic
  src/symbolic/symbolic_model.cpp
)
add_library(cellplan::symbolic ALIAS cellplan_symbolic)
target_compile_features(cellplan_symbolic PUBLIC cxx_std_17)
target_include_directories(cellplan_symbolic PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(cellplan_symbolic PUBLIC cellplan_core PkgConfig::GINAC)
cellplan_warnings(cellplan_symbolic)

# ---- pipeline: a cell planned as the CLI plans it (collision scene, proposals) --
add_library(cellplan_pipeline
  src/pipeline/pipeline.cpp
  src/pipeline/pick_and_place.cpp
)
add_library(cellplan::pipeline ALIAS cellplan_pipeline)
target_compile_features(cellplan_pipeline PUBLIC cxx_std_17)
target_include_directories(cellplan_pipeline PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(cellplan_pipeline PUBLIC cellplan_core cellplan_collision cellplan_curves)
cellplan_warnings(cellplan_pipeline)

# ---- layout sweep: many variants of a cell, locally or as a Slurm job array --
# sweep.html is web code beside the report's (src/report/sweep.*, linted with it).
cellplan_embed_page(sweep_page sweep.html kSweepHtml src/report/sweep.html src/report/sweep.css
  src/report/error_capture.js src/report/sweep.js)
add_library(cellplan_sweep
  src/sweep/sweep_file.cpp
  src/sweep/sweep_run.cpp
  src/sweep/sweep_html.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/sweep_page.cpp
  src/sweep/slurm.cpp
)
add_library(cellplan::sweep ALIAS cellplan_sweep)
target_compile_features(cellplan_sweep PUBLIC cxx_std_17)
target_include_directories(cellplan_sweep PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(cellplan_sweep PUBLIC cellplan_io cellplan_pipeline
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
cellplan_warnings(cellplan_sweep)
cellplan_fuzz_coverage(cellplan_sweep)

# ---- CLI: a thin layer over the library -----------------------------------
add_executable(cellplan src/cli/main.cpp)
target_compile_definitions(cellplan PRIVATE CELLPLAN_VERSION="${PROJECT_VERSION}")
target_link_libraries(cellplan PRIVATE cellplan_io cellplan_pipeline cellplan_symbolic cellplan_sweep)
cellplan_warnings(cellplan)

# ---- Python: the module `cellplan` (src/python, tests/python) ---------------
if(CELLPLAN_PYTHON)
  # Debian's python3, whose python3-numpy and python3-pytest the tests use, unless a
  # Python is named with -DPython3_EXECUTABLE (a pyenv or venv earlier in PATH is not
  # taken by accident).
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 REQUIRED CONFIG)
  pybind11_add_module(cellplan_python src/python/cellplan_module.cpp)
  set_target_properties(cellplan_python PROPERTIES OUTPUT_NAME cellplan LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
  target_link_libraries(cellplan_python PRIVATE cellplan_io cellplan_pipeline)
  cellplan_warnings(cellplan_python)
  set(CELLPLAN_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
      CACHE PATH "Where cmake --install puts the Python module (relative to the prefix)")
  install(TARGETS cellplan_python LIBRARY DESTINATION ${CELLPLAN_PYTHON_INSTALL_DIR})
endif()

if(CELLPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CELLPLAN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(CELLPLAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CELLPLAN_FUZZ needs clang (CC=clang CXX=clang++)")
  endif()
  add_subdirectory(tests/fuzz)
endif()

include(GNUInstallDirs)
install(TARGETS cellplan_core cellplan_io cellplan_collision cellplan_curves cellplan_symbolic cellplan_pipeline cellplan_sweep cellplan EXPORT cellplanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/cellplan DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT cellplanTargets NAMESPACE cellplan:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cellplan)
# find_package(cellplan): the targets cellplan::core, ::io, ::collision, ::curves,
# ::symbolic, ::pipeline, ::sweep and the program cellplan::cellplan, their dependencies
# found by the config (tests/consumer builds against it).
foreach(lib core io collision curves symbolic pipeline sweep)
  set_target_properties(cellplan_${lib} PROPERTIES EXPORT_NAME ${lib})
endforeach()
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/cellplanConfig.cmake.in ${CMAKE_BINARY_DIR}/cellplanConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cellplan)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cellplanConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cellplanConfig.cmake ${CMAKE_BINARY_DIR}/cellplanConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cellplan)
