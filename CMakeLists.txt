cmake_minimum_required(VERSION 3.25)
project(tensegrity VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Unity builds: each target's sources compiled in batches of 8, so that the heavy headers
# (CLI11, nlohmann/json, Eigen, gemmi, gtest) are parsed and their inline code emitted once a
# batch instead of once a file (measured: the release build 569 s -> about 305 s on 2 cores).
# -DTSG_UNITY_BUILD=OFF compiles file by file (a change then recompiles one file, not its batch).
option(TSG_UNITY_BUILD "Compile each target's sources in batches (faster whole builds)" ON)
set(CMAKE_UNITY_BUILD ${TSG_UNITY_BUILD})
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
# RelWithDebInfo defaults to -O2; the engine's hot loops want -O3.
string(REPLACE "-O2" "-O3" CMAKE_CXX_FLAGS_RELWITHDEBINFO "${CMAKE_CXX_FLAGS_RELWITHDEBINFO}")

find_package(OpenMP REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)  # gemmi reads gzipped PDB / mmCIF through it
# The viewer: GLFW windows, libepoxy for OpenGL and EGL entry points, Dear ImGui (Debian's
# static library with its GLFW and OpenGL 3 backends), libpng for pictures.
find_package(glfw3 3.3 REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(epoxy REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(imgui REQUIRED IMPORTED_TARGET imgui)
# VR: Debian's OpenXR loader and headers; X11 for the OpenGL (GLX) binding.
find_package(OpenXR 1.0.20 REQUIRED)
find_package(X11 REQUIRED)

# The libraries link into the Python module (a shared object) as well as into the programs.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wall> $<$<COMPILE_LANGUAGE:CXX>:-Wextra>
                    $<$<COMPILE_LANGUAGE:CXX>:-Wpedantic>)
# Warnings are errors in the project's own C++ (the build ./tsg test uses; third-party headers
# come from system include folders, where the compiler does not warn). -DTSG_WERROR=OFF for a
# compiler other than Debian 12's g++ that warns about more.
option(TSG_WERROR "Treat warnings in the project's C++ as errors" ON)
if(TSG_WERROR)
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Werror>)
endif()

# Sanitizer builds (the presets asan and tsan, which ./tsg test runs): TSG_SANITIZE is a list
# for -fsanitize=, e.g. "address,undefined" or "thread". Every report stops the test that made
# it (no recovery), so that ctest counts it as a failure. g++ 12 at -O1 with the sanitizers'
# instrumentation warns that libstdc++'s own <regex> moves a std::function that "may be used
# uninitialized" (seen in view.cpp); that warning stays a warning there, and an error in the
# release build.
set(TSG_SANITIZE "" CACHE STRING "Sanitizers for -fsanitize= (empty: none)")
if(TSG_SANITIZE)
  add_compile_options("$<$<COMPILE_LANGUAGE:CXX>:-fsanitize=${TSG_SANITIZE}>"
                      $<$<COMPILE_LANGUAGE:CXX>:-fno-sanitize-recover=all>
                      $<$<COMPILE_LANGUAGE:CXX>:-fno-omit-frame-pointer>
                      $<$<COMPILE_LANGUAGE:CXX>:-Wno-error=maybe-uninitialized>)
  add_link_options(-fsanitize=${TSG_SANITIZE})
endif()

# The cuda backend, built when a CUDA compiler is found (docs/architecture.md); -DTSG_CUDA=OFF
# builds without it. Real code for sm_80 (A100), real code and PTX for sm_90 (H100 and later).
option(TSG_CUDA "Build the cuda backend when a CUDA compiler is found" ON)
if(TSG_CUDA)
  include(CheckLanguage)
  if(NOT DEFINED CMAKE_CUDA_COMPILER AND NOT DEFINED ENV{CUDACXX} AND EXISTS /usr/local/cuda/bin/nvcc)
    set(CMAKE_CUDA_COMPILER /usr/local/cuda/bin/nvcc)
  endif()
  check_language(CUDA)
endif()
if(TSG_CUDA AND CMAKE_CUDA_COMPILER)
  if(NOT DEFINED CMAKE_CUDA_HOST_COMPILER)
    set(CMAKE_CUDA_HOST_COMPILER ${CMAKE_CXX_COMPILER})
  endif()
  if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
    set(CMAKE_CUDA_ARCHITECTURES 80-real 90)
  endif()
  enable_language(CUDA)
  # CMake 3.25 knows no C++20 flag for nvcc (CUDA 12+ has it); CUDA takes CXX_STANDARD.
  if(NOT CMAKE_CUDA20_STANDARD_COMPILE_OPTION)
    set(CMAKE_CUDA20_STANDARD_COMPILE_OPTION -std=c++20)
    set(CMAKE_CUDA20_EXTENSION_COMPILE_OPTION -std=c++20)
  endif()
  if(CMAKE_CUDA_COMPILER_VERSION VERSION_LESS 12.0)
    message(STATUS "cuda backend: off (nvcc ${CMAKE_CUDA_COMPILER_VERSION}; C++20 needs 12 or later)")
  else()
    find_package(CUDAToolkit REQUIRED)
    set(TSG_HAVE_CUDA ON)
    message(STATUS "cuda backend: on (${CMAKE_CUDA_COMPILER}, architectures ${CMAKE_CUDA_ARCHITECTURES})")
  endif()
elseif(TSG_CUDA)
  message(STATUS "cuda backend: off (no CUDA compiler found)")
else()
  message(STATUS "cuda backend: off (TSG_CUDA=OFF)")
endif()

# The lammps backend (docs/mpi.md), built when CMake finds LAMMPS's library and MPI (Debian:
# liblammps-dev, libopenmpi-dev); -DTSG_LAMMPS=OFF builds without it. Not in the sanitizer builds:
# Open MPI's allocations at MPI_Init are reported as leaks (LeakSanitizer) and its progress
# threads as races (ThreadSanitizer); the release build runs its tests.
option(TSG_LAMMPS "Build the lammps backend when LAMMPS and MPI are found" ON)
if(TSG_LAMMPS AND NOT TSG_SANITIZE)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    find_package(LAMMPS CONFIG QUIET)
  endif()
  if(MPI_CXX_FOUND AND LAMMPS_FOUND)
    set(TSG_HAVE_LAMMPS ON)
    message(STATUS "lammps backend: on (LAMMPS ${LAMMPS_VERSION}, MPI ${MPI_CXX_VERSION}, ${MPIEXEC_EXECUTABLE})")
  elseif(NOT MPI_CXX_FOUND)
    message(STATUS "lammps backend: off (no MPI found: apt-get install libopenmpi-dev openmpi-bin)")
  else()
    message(STATUS "lammps backend: off (no LAMMPS library found: apt-get install liblammps-dev)")
  endif()
elseif(TSG_LAMMPS)
  message(STATUS "lammps backend: off (not in the sanitizer builds)")
else()
  message(STATUS "lammps backend: off (TSG_LAMMPS=OFF)")
endif()

# The Python module `tensegrity` (docs/python.md): pybind11 and numpy from Debian, for Debian's
# python3 (/usr/bin/python3 where it exists, so that a Python of one's own on PATH is not
# taken). Not in the sanitizer builds: an instrumented module cannot load into an uninstrumented
# interpreter.
option(TSG_PYTHON "Build the Python module" ON)
if(TSG_PYTHON AND NOT TSG_SANITIZE)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG REQUIRED)
  set(TSG_HAVE_PYTHON ON)
endif()

# The interpreter of the plotting script (src/plot/tsg_plot.py, Debian's python3-matplotlib):
# Debian's python3 where it exists, whatever python3 comes first on PATH otherwise.
if(EXISTS /usr/bin/python3)
  set(TSG_PYTHON3 /usr/bin/python3)
else()
  set(TSG_PYTHON3 python3)
endif()

add_subdirectory(src)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
