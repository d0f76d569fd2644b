# A renderer's project: it asks the installed package for the far and osd components only,
# with OpenMesh, Boost and Eigen made unfindable, so it proves that those components need
# OpenSubdiv alone (runComponents.cmake then checks the program's shared libraries).
cmake_minimum_required(VERSION 3.16)
project(isubd_renderer_only LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(isubd REQUIRED COMPONENTS far osd)
add_executable(rendererOnly main.cpp)
target_link_libraries(rendererOnly PRIVATE isubd::far isubd::osd)
