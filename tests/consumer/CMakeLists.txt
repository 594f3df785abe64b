# A program built against the installed cellplan package, as a user's project would be
# (tests/consumer/run.sh installs the build, configures this with CMAKE_PREFIX_PATH and
# runs it).
cmake_minimum_required(VERSION 3.22)
project(cellplan_consumer LANGUAGES CXX)
find_package(cellplan 0.1 REQUIRED)
add_executable(cellplan_consumer consumer.cpp)
target_link_libraries(cellplan_consumer PRIVATE cellplan::io cellplan::pipeline)
# The README's C++ example, as run.sh extracts it: it must build as printed.
if(EXISTS "${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp")
  add_executable(readme_example "${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp")
  target_link_libraries(readme_example PRIVATE cellplan::io cellplan::pipeline)
endif()
