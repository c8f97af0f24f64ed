# Stand-ins for vehicle software: find the installed package and link its imported targets.
#   consumer     g2t::runtime only: a library file, an in-memory map, two threads on one PlanningContext
#   consumer_io  g2t::runtime + g2t::io: a scenario file (ROS map) planned end to end
#   consumer_refine  + g2t::refine: the scenario planned and refined from its exact start to its exact goal
cmake_minimum_required(VERSION 3.18)
project(g2t_consumer LANGUAGES C CXX)
find_package(g2t REQUIRED COMPONENTS io refine)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE g2t::runtime)
add_executable(consumer_io main_io.cpp)
target_link_libraries(consumer_io PRIVATE g2t::runtime g2t::io)
add_executable(consumer_refine main_refine.cpp)
target_link_libraries(consumer_refine PRIVATE g2t::refine g2t::io)
