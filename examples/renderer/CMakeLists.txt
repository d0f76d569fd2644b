# The renderer example, built against the installed isubd package (as a renderer would).
cmake_minimum_required(VERSION 3.16)
project(isubd_renderer_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(isubd REQUIRED)
add_executable(rendererKobbelt rendererKobbelt.cpp)
target_link_libraries(rendererKobbelt PRIVATE isubd::isubd)
# Warning-free with the library's own flags (isubd_set_warnings).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(rendererKobbelt PRIVATE -Wall -Wextra -Wpedantic)
endif()
