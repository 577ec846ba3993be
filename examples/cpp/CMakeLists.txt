# A program of your own on the installed Umbra (README.md, "Use Umbra from C++"):
#   cmake --install build --prefix ~/umbra
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=~/umbra && cmake --build build-example
#   build-example/lit_fractions [SCENARIO.json [AT]]
cmake_minimum_required(VERSION 3.25)
project(umbra_example LANGUAGES CXX)

find_package(Umbra 0.1 REQUIRED)

add_executable(lit_fractions main.cpp)
# Umbra::scenario brings what it builds on (flight, model, Eigen); the solvers are linked through it.
target_link_libraries(lit_fractions PRIVATE Umbra::scenario)
