# Out-of-tree consumer: configure with -DCMAKE_PREFIX_PATH=<mvfit install prefix>.
cmake_minimum_required(VERSION 3.16)
project(mvfit_counts_cmake LANGUAGES C)

find_package(mvfit 0.1 REQUIRED)

add_executable(mvfit-counts main.c)
target_link_libraries(mvfit-counts PRIVATE mvfit::mvfit)
