cmake_minimum_required(VERSION 3.25)
project(pivot VERSION 0.1.0 LANGUAGES C CXX)

# Powell & Ames, "Mechanics-Based Control of Underactuated 3D Robotic Walking" as a DDS stack.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PIVOT_SANITIZE "Build with AddressSanitizer and UBSan (debug test configuration)" OFF)
add_compile_options(-Wall -Wextra)
if(PIVOT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CycloneDDS REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# Where the project's own configs live, compiled in as defaults for services and tests.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
set(PIVOT_DEPLOY_DIR "${CMAKE_CURRENT_SOURCE_DIR}/deploy")

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(services)
add_subdirectory(tools)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
