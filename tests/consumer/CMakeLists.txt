# A minimal project that uses isubd as an installed CMake package.
cmake_minimum_required(VERSION 3.16)
project(isubd_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(isubd REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE isubd::isubd)
