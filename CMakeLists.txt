cmake_minimum_required(VERSION 3.22)
project(rockdem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ROCKDEM_TESTS "Build the GoogleTest suite" ON)
option(ROCKDEM_BENCH "Build the Google Benchmark suite" ON)
# The force kernel runs on SIMD packs as wide as the CPU allows (8 doubles
# with AVX-512); -march=native lets the compiler use them. Off for a binary
# meant to run on other machines.
option(ROCKDEM_NATIVE "Optimise for the CPU of this machine (-march=native)" ON)

find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)

# Warnings on everywhere. No -ffast-math and no FMA contraction: results must
# be bit-identical for any thread count and must not change with the
# compiler's choice of fusing a multiply-add in one loop and not another.
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off -fno-math-errno)
if(ROCKDEM_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native ROCKDEM_HAS_MARCH_NATIVE)
  if(ROCKDEM_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
  endif()
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

file(GLOB_RECURSE ROCKDEM_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
# Which sources made a result (src/io/build_identity.hpp): a digest of the
# code of src/ and app/ (not their comments), taken again whenever one of
# them changes.
file(GLOB_RECURSE ROCKDEM_RESULT_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*
     ${PROJECT_SOURCE_DIR}/app/*)
set(ROCKDEM_DIGEST_HEADER ${PROJECT_BINARY_DIR}/generated/source_digest.hpp)
add_custom_command(
  OUTPUT ${ROCKDEM_DIGEST_HEADER}
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${ROCKDEM_DIGEST_HEADER} -P
          ${PROJECT_SOURCE_DIR}/cmake/source_digest.cmake
  DEPENDS ${ROCKDEM_RESULT_SOURCES} ${PROJECT_SOURCE_DIR}/cmake/source_digest.cmake
          ${PROJECT_SOURCE_DIR}/cmake/source_digest.py
  COMMENT "Digest of the sources that compute results")
add_library(rockdem_lib STATIC ${ROCKDEM_SOURCES} ${ROCKDEM_DIGEST_HEADER})
target_include_directories(rockdem_lib PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_include_directories(rockdem_lib PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(rockdem_lib PUBLIC OpenMP::OpenMP_CXX fmt::fmt tomlplusplus::tomlplusplus
                                         Eigen3::Eigen)
target_compile_definitions(rockdem_lib PUBLIC
  ROCKDEM_VERSION="${PROJECT_VERSION}"
  ROCKDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The commands (app/) as a library: the rockdem executable and the Python
# module run the very same code.
file(GLOB ROCKDEM_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/app/*.cpp)
list(REMOVE_ITEM ROCKDEM_APP_SOURCES ${PROJECT_SOURCE_DIR}/app/main.cpp)
add_library(rockdem_app STATIC ${ROCKDEM_APP_SOURCES})
target_include_directories(rockdem_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rockdem_app PUBLIC rockdem_lib CLI11::CLI11)
# With MPI (Open MPI: libopenmpi-dev, which scripts/setup.sh installs), the
# executable is also an MPI program: under mpirun its ranks share the
# independent simulations of a command (mpi/, docs/cluster.md). Started
# without mpirun it is the same program as without MPI.
option(ROCKDEM_MPI "Build with MPI when it is found" ON)
if(ROCKDEM_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(ROCKDEM_MPI AND MPI_CXX_FOUND)
  add_executable(rockdem ${PROJECT_SOURCE_DIR}/mpi/mpi_main.cpp ${PROJECT_SOURCE_DIR}/mpi/mpi_farm.cpp)
  target_link_libraries(rockdem PRIVATE rockdem_app MPI::MPI_CXX)
  message(STATUS "rockdem: with MPI (${MPIEXEC_EXECUTABLE})")
else()
  add_executable(rockdem ${PROJECT_SOURCE_DIR}/app/main.cpp)
  target_link_libraries(rockdem PRIVATE rockdem_app)
  message(STATUS "rockdem: without MPI (install libopenmpi-dev for mpirun)")
endif()

# The Python module (python/): built when pybind11 and Python's headers are
# there (scripts/setup.sh installs them); `import rockdem` with
# PYTHONPATH=build/python.
option(ROCKDEM_PYTHON "Build the Python module (pybind11)" ON)
if(ROCKDEM_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)  # Debian's, with NumPy and pytest
  endif()
  find_package(Python COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND AND Python_FOUND)
    # Position-independent for the module; without semantic interposition
    # the compiler still inlines and calls directly as in the executable.
    set_target_properties(rockdem_lib rockdem_app PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(rockdem_lib PRIVATE -fno-semantic-interposition)
    target_compile_options(rockdem_app PRIVATE -fno-semantic-interposition)
    # NO_EXTRAS: no link-time optimisation of its own, the engine as the CLI has it.
    pybind11_add_module(_rockdem NO_EXTRAS ${PROJECT_SOURCE_DIR}/python/rockdem_module.cpp)
    target_link_libraries(_rockdem PRIVATE rockdem_app)
    set_target_properties(_rockdem PROPERTIES LIBRARY_OUTPUT_DIRECTORY
                                              ${PROJECT_BINARY_DIR}/python/rockdem)
    # The package's Python files beside the module, copied again whenever
    # one changes (a copy made only when the module relinks left an edited
    # __init__.py out of the build).
    file(GLOB rockdem_python_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/rockdem/*.py)
    set(rockdem_python_copies "")
    foreach(source ${rockdem_python_files})
      get_filename_component(name ${source} NAME)
      set(copy ${PROJECT_BINARY_DIR}/python/rockdem/${name})
      add_custom_command(OUTPUT ${copy} DEPENDS ${source}
        COMMAND ${CMAKE_COMMAND} -E copy ${source} ${copy})
      list(APPEND rockdem_python_copies ${copy})
    endforeach()
    add_custom_target(rockdem_python_package ALL DEPENDS ${rockdem_python_copies})
    add_dependencies(_rockdem rockdem_python_package)
    message(STATUS "rockdem: Python module for ${Python_EXECUTABLE}")
  else()
    message(STATUS "rockdem: no Python module (install pybind11-dev and python3-dev)")
  endif()
endif()

if(ROCKDEM_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB ROCKDEM_TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/*.cpp)
  add_executable(rockdem_tests ${ROCKDEM_TEST_SOURCES})
  target_link_libraries(rockdem_tests PRIVATE rockdem_app GTest::gtest GTest::gtest_main)
  target_include_directories(rockdem_tests PRIVATE ${PROJECT_SOURCE_DIR})  # app/ headers
  target_compile_definitions(rockdem_tests PRIVATE
    ROCKDEM_BINARY="$<TARGET_FILE:rockdem>")
  if(ROCKDEM_MPI AND MPI_CXX_FOUND)
    target_compile_definitions(rockdem_tests PRIVATE ROCKDEM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
  add_dependencies(rockdem_tests rockdem)
  # One process for the whole suite, so the packings the tests share are made
  # once (tests/helpers.hpp caches them in memory).
  add_test(NAME rockdem_tests COMMAND rockdem_tests --gtest_color=no)
  set_tests_properties(rockdem_tests PROPERTIES TIMEOUT 900)
endif()

if(ROCKDEM_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB ROCKDEM_BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*.cpp)
  if(ROCKDEM_BENCH_SOURCES)
    # Not built by default (the test command does not need it):
    # cmake --build build --target rockdem_bench
    add_executable(rockdem_bench EXCLUDE_FROM_ALL ${ROCKDEM_BENCH_SOURCES})
    target_link_libraries(rockdem_bench PRIVATE rockdem_lib benchmark::benchmark)
  endif()
endif()
