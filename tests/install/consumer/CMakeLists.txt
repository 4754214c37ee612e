# A project outside cbfnav's tree that uses an installed cbfnav through its package config.
cmake_minimum_required(VERSION 3.25)
project(cbfnav_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(cbfnav CONFIG REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE cbfnav::solvers cbfnav::core cbfnav::estimation)
