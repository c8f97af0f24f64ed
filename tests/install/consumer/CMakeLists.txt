# A stand-in for vehicle software: finds the installed runtime package and links one imported target.
cmake_minimum_required(VERSION 3.18)
project(g2t_consumer LANGUAGES C CXX)
find_package(g2t REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE g2t::runtime)
