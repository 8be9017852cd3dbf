# Programs against the installed nefsim package (docs/cpp-api.md), built with the compiler's
# default flags:
#   cmake -S examples/cpp -B build-examples -DCMAKE_PREFIX_PATH=<prefix> -DCMAKE_BUILD_TYPE=Release
#   cmake --build build-examples
cmake_minimum_required(VERSION 3.25)
project(nefsim_examples CXX)

find_package(nefsim REQUIRED)

foreach(example cartpole_spiking_lqr custom_plant seed_sweep)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE nefsim::nefsim)
endforeach()
