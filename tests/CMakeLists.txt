find_package(GTest REQUIRED)
include(GoogleTest)

add_library(cellplan_test_support STATIC test_support.cpp)
target_link_libraries(cellplan_test_support PUBLIC cellplan_io GTest::gtest)
target_compile_definitions(cellplan_test_support PUBLIC
  CELLPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CELLPLAN_PAPER_DIR="${PROJECT_SOURCE_DIR}/tests/data/paper"
  CELLPLAN_BINARY="$<TARGET_FILE:cellplan>"
  $<$<BOOL:${CELLPLAN_SANITIZE}>:CELLPLAN_SANITIZED>)
cellplan_warnings(cellplan_test_support)

set(CELLPLAN_TESTS
  forward_kinematics_test
  urdf_loader_test
  cell_loader_test
  cell_model_test
  parallel_test
  ik_all_solutions_test
  configuration_graph_test
  paper_example_test
  time_scaling_test
  polynomial_test
  joint_path_test
  time_optimal_test
  timing_test
  planner_test
  collision_test
  collision_planner_test
  convex_distance_test
  carried_part_test
  task_cycle_test
  robot_data_test
  mesh_loader_test
  proposal_test
  symbolic_test
  workspace_test
  report_test
  opw_test
  ur_kinematics_test
  export_test
  dynamics_test
  cli_test
  hostile_input_test
  security_test
  plan_soak_test
  sweep_test
  stage_test
  published_robots_test
  convex_cover_test
)
foreach(t ${CELLPLAN_TESTS})
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE cellplan_test_support GTest::gtest_main)
  cellplan_warnings(${t})
  # The meshes' convex covers cached in the build tree, not in the user's ~/.cache.
  gtest_discover_tests(${t} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 30
                       PROPERTIES ENVIRONMENT "CELLPLAN_CACHE_DIR=${CMAKE_BINARY_DIR}/test_cache")
endforeach()
add_dependencies(cli_test cellplan)
target_link_libraries(stage_test PRIVATE cellplan_pipeline)
target_link_libraries(cell_loader_test PRIVATE cellplan_collision)
add_dependencies(sweep_test cellplan)
target_link_libraries(sweep_test PRIVATE cellplan_sweep yaml-cpp)
add_dependencies(export_test cellplan)
target_link_libraries(export_test PRIVATE cellplan_pipeline)
add_dependencies(timing_test cellplan)
add_dependencies(hostile_input_test cellplan)
add_dependencies(security_test cellplan)
target_link_libraries(security_test PRIVATE cellplan_sweep)
target_link_libraries(hostile_input_test PRIVATE cellplan_collision)

find_package(orocos_kdl REQUIRED)
target_include_directories(dynamics_test PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(dynamics_test PRIVATE ${orocos_kdl_LIBRARIES})
target_include_directories(time_optimal_test PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(time_optimal_test PRIVATE ${orocos_kdl_LIBRARIES})
target_link_libraries(collision_test PRIVATE cellplan_collision)
target_link_libraries(collision_planner_test PRIVATE cellplan_collision)
target_link_libraries(convex_distance_test PRIVATE cellplan_collision fcl)
target_link_libraries(proposal_test PRIVATE cellplan_pipeline)
target_link_libraries(carried_part_test PRIVATE cellplan_pipeline)
target_link_libraries(task_cycle_test PRIVATE cellplan_pipeline)
target_link_libraries(robot_data_test PRIVATE fcl)
add_dependencies(proposal_test cellplan)
target_link_libraries(symbolic_test PRIVATE cellplan_symbolic)
add_dependencies(report_test cellplan)
target_link_libraries(opw_test PRIVATE cellplan_pipeline)
target_link_libraries(parallel_test PRIVATE cellplan_pipeline)
target_include_directories(cell_model_test PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(cell_model_test PRIVATE cellplan_pipeline ${orocos_kdl_LIBRARIES})
target_include_directories(published_robots_test PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(published_robots_test PRIVATE cellplan_pipeline ${orocos_kdl_LIBRARIES})
target_link_libraries(convex_cover_test PRIVATE cellplan_pipeline)

# No function in src/ over 150 lines (generated code aside): each one job (issue 33).
add_test(NAME Style.NoFunctionOver150Lines COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/function_lengths.py ${PROJECT_SOURCE_DIR})
add_test(NAME Style.StagesReadTheRunNotTheCell COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/stage_inputs.py ${PROJECT_SOURCE_DIR})

# The report page's HTML and JavaScript (src/report/), linted as web code.
add_test(NAME ReportWebLint COMMAND bash ${PROJECT_SOURCE_DIR}/tests/report_lint.sh ${PROJECT_SOURCE_DIR}/src/report)

# cellplan as a library: a program built against the installed package, and the Python
# module under pytest. Neither in the sanitizer build (an instrumented module cannot be
# loaded into Python; the package is the Release one).
if(NOT CELLPLAN_SANITIZE AND NOT CELLPLAN_FUZZ)
  add_test(NAME Package.AConsumerBuildsAgainstTheInstalledPackage
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/consumer/run.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(Package.AConsumerBuildsAgainstTheInstalledPackage PROPERTIES TIMEOUT 900)
  # Docs that cannot drift: the figures README.md and docs/*.md quote, re-run (Release
  # only: the sanitizers would only make the same plans slower).
  # The shipped cells' plans byte for byte as stored (tests/data/golden_plans.json): a
  # refactoring changes none; a change meant to alter plans updates the file.
  add_test(NAME Golden.ShippedCellsPlanAsStored
           COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/golden_plans.py --cellplan $<TARGET_FILE:cellplan>)
  set_tests_properties(Golden.ShippedCellsPlanAsStored PROPERTIES TIMEOUT 600
                       ENVIRONMENT "CELLPLAN_CACHE_DIR=${CMAKE_BINARY_DIR}/test_cache")
  if(CELLPLAN_BUILD_BENCHMARKS)
    add_test(NAME Docs.QuotedFiguresMatchARun
             COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/docs_figures.py --quick
                     --cellplan $<TARGET_FILE:cellplan> --bench-dir ${CMAKE_BINARY_DIR}/bench)
    set_tests_properties(Docs.QuotedFiguresMatchARun PROPERTIES TIMEOUT 600
                         ENVIRONMENT "CELLPLAN_CACHE_DIR=${CMAKE_BINARY_DIR}/test_cache")
  endif()
endif()
if(CELLPLAN_PYTHON)
  add_test(NAME Python.ModuleMatchesTheCli
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(Python.ModuleMatchesTheCli PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CELLPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR};CELLPLAN_BINARY=$<TARGET_FILE:cellplan>")
endif()
