# A project outside quicksand that uses the installed engine (tests/install/install_test.sh).
cmake_minimum_required(VERSION 3.25)
project(quicksand_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(quicksand 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE quicksand::engine)
