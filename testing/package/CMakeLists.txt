# A program of a user's own against an installed KME (testing/package_test.sh builds it):
#   find_package(kme REQUIRED COMPONENTS core), then kme::core and kme::executor
cmake_minimum_required(VERSION 3.16)
project(kme_package_consumer LANGUAGES CXX)
find_package(kme 0.1 REQUIRED COMPONENTS core)
add_executable(kme-package-consumer main.cpp)
target_link_libraries(kme-package-consumer PRIVATE kme::core kme::executor)
target_compile_definitions(kme-package-consumer PRIVATE KME_DATA_DIR="${KME_DATA_DIR}")
