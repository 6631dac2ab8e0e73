# A tiny project that uses an installed blockwork, as a user's would.
cmake_minimum_required(VERSION 3.20)
project(blockwork_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(blockwork REQUIRED)
add_executable(downstream main.cc)
target_link_libraries(downstream PRIVATE blockwork::framework)
