cmake_minimum_required(VERSION 3.18)
project(mlsls VERSION 0.1.0 LANGUAGES C CXX)

# --- Options -------------------------------------------------------------------------------
set(MLSLS_CUDA "AUTO" CACHE STRING "Build the CUDA kernels: AUTO (if nvcc is found), ON, OFF")
set_property(CACHE MLSLS_CUDA PROPERTY STRINGS AUTO ON OFF)
option(MLSLS_TESTS "Build the GoogleTest suite" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# --- Dependencies ----------------------------------------------------------------------------
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(PkgConfig REQUIRED)
# Debian's petsc-dev installs PETSc.pc under its own prefix, not on the default search path.
file(GLOB _petsc_pc_dirs /usr/lib/petscdir/petsc*/*-real/lib/pkgconfig /usr/lib/petsc/lib/pkgconfig)
string(JOIN ":" _petsc_pc_path $ENV{PKG_CONFIG_PATH} ${_petsc_pc_dirs})
set(ENV{PKG_CONFIG_PATH} "${_petsc_pc_path}")
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-openmpi)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

if(MLSLS_CUDA STREQUAL "AUTO")
  include(CheckLanguage)
  check_language(CUDA)
  set(MLSLS_WITH_CUDA ${CMAKE_CUDA_COMPILER})
elseif(MLSLS_CUDA)
  set(MLSLS_WITH_CUDA ON)
else()
  set(MLSLS_WITH_CUDA OFF)
endif()
if(MLSLS_WITH_CUDA)
  if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
    set(CMAKE_CUDA_ARCHITECTURES 90) # Hopper (H100/H200)
  endif()
  enable_language(CUDA)
  set(CMAKE_CUDA_STANDARD 17)
  message(STATUS "mlsls: CUDA kernels ON (architectures ${CMAKE_CUDA_ARCHITECTURES})")
else()
  message(STATUS "mlsls: CUDA kernels OFF (CPU path only)")
endif()

# Warnings are errors on our own code only.
set(MLSLS_WARNINGS -Wall -Wextra -Werror)

# --- Library ---------------------------------------------------------------------------------
# One library, modules in dependency order (DESIGN.md section 6).
file(GLOB MLSLS_SOURCES CONFIGURE_DEPENDS
  src/core/*.cpp src/grid/*.cpp src/particles/*.cpp src/mls/*.cpp src/levelset/*.cpp src/flow/*.cpp src/scene/*.cpp src/io/*.cpp src/app/*.cpp)
add_library(mlsls_lib STATIC ${MLSLS_SOURCES})
target_include_directories(mlsls_lib PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(mlsls_lib PUBLIC PkgConfig::PETSC PkgConfig::HDF5 MPI::MPI_CXX Eigen3::Eigen)
target_compile_options(mlsls_lib PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${MLSLS_WARNINGS}>)
if(MLSLS_WITH_CUDA)
  file(GLOB MLSLS_CUDA_SOURCES CONFIGURE_DEPENDS cuda/*.cu)
  target_sources(mlsls_lib PRIVATE ${MLSLS_CUDA_SOURCES})
  target_compile_definitions(mlsls_lib PUBLIC MLSLS_HAVE_CUDA=1)
  find_package(CUDAToolkit REQUIRED)
  target_link_libraries(mlsls_lib PUBLIC CUDA::cudart)
  # No fused multiply-adds on the device: the host code (x86-64, no -march) has none either,
  # so the kernels' IEEE arithmetic, and with it the tracking's answers, are the CPU's.
  target_compile_options(mlsls_lib PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--fmad=false>)
endif()

add_executable(mlsls src/main.cpp)
target_link_libraries(mlsls PRIVATE mlsls_lib)
target_compile_options(mlsls PRIVATE ${MLSLS_WARNINGS})

file(GLOB MLSLS_BENCH_SOURCES CONFIGURE_DEPENDS src/bench/*.cpp)
add_executable(mlsls-bench ${MLSLS_BENCH_SOURCES})
target_link_libraries(mlsls-bench PRIVATE mlsls_lib)
target_compile_options(mlsls-bench PRIVATE ${MLSLS_WARNINGS})

# --- Tests -----------------------------------------------------------------------------------
if(MLSLS_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
