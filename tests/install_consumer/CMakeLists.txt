# A separate ODE program that finds the installed flexride with find_package.
cmake_minimum_required(VERSION 3.18)
project(flexride_consumer LANGUAGES C)
find_package(flexride REQUIRED)
add_executable(consumer consumer.c)
target_link_libraries(consumer PRIVATE flexride::flexride)
