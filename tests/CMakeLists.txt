# One GoogleTest binary per module; mlsls_add_mpi_test registers it on 1, 2 and 4 ranks, so
# a halo or decomposition bug shows up as a rank-count mismatch.
find_package(GTest REQUIRED)

set(MLSLS_MPIEXEC ${MPIEXEC_EXECUTABLE})
# Root in CI containers, and 4 ranks on 2 cores: both need Open MPI's consent.
set(MLSLS_MPIEXEC_FLAGS --oversubscribe --allow-run-as-root)

add_library(mlsls_test_main STATIC test_main.cpp)
target_link_libraries(mlsls_test_main PUBLIC mlsls_lib GTest::gtest)
target_include_directories(mlsls_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

function(mlsls_add_mpi_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;RANKS" ${ARGN})
  if(NOT ARG_RANKS)
    set(ARG_RANKS 1 2 4)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE mlsls_test_main)
  target_compile_options(${name} PRIVATE ${MLSLS_WARNINGS})
  foreach(n ${ARG_RANKS})
    add_test(NAME ${name}.np${n}
             COMMAND ${MLSLS_MPIEXEC} ${MLSLS_MPIEXEC_FLAGS} -n ${n} $<TARGET_FILE:${name}>)
    set_tests_properties(${name}.np${n} PROPERTIES PROCESSORS ${n} TIMEOUT 600
                         ENVIRONMENT "OMPI_MCA_rmaps_base_oversubscribe=1")
  endforeach()
endfunction()

mlsls_add_mpi_test(test_core SOURCES core/test_parameters.cpp)
mlsls_add_mpi_test(test_grid SOURCES grid/test_grid.cpp)
mlsls_add_mpi_test(test_scene SOURCES scene/test_scene.cpp)
# The input files are read relative to the repository root, as a user runs them.
mlsls_add_mpi_test(test_inputs SOURCES scene/test_inputs.cpp RANKS 1 2)
foreach(n 1 2)
  set_tests_properties(test_inputs.np${n} PROPERTIES WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endforeach()
mlsls_add_mpi_test(test_io SOURCES io/test_output.cpp io/test_checkpoint.cpp)
mlsls_add_mpi_test(test_mls SOURCES mls/test_mls.cpp RANKS 1)
mlsls_add_mpi_test(test_redistance SOURCES levelset/test_redistance.cpp)
mlsls_add_mpi_test(test_surfaces SOURCES levelset/test_surfaces.cpp)
mlsls_add_mpi_test(test_pressure_projection SOURCES flow/test_pressure_projection.cpp)
# The singular closed box runs inputs/life_cycle_of_a_bubble_2d.opts from the source tree.
target_compile_definitions(test_pressure_projection PRIVATE MLSLS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
mlsls_add_mpi_test(test_surface_tension SOURCES flow/test_surface_tension.cpp)
target_compile_definitions(test_surface_tension PRIVATE MLSLS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
mlsls_add_mpi_test(test_advect_velocity SOURCES flow/test_advect_velocity.cpp)
mlsls_add_mpi_test(test_viscous_diffusion SOURCES flow/test_viscous_diffusion.cpp)
mlsls_add_mpi_test(test_tracking SOURCES validation/test_tracking.cpp)
mlsls_add_mpi_test(test_topology SOURCES validation/test_topology.cpp)
# Zalesak's disk runs inputs/validation/zalesak.opts from the source tree.
mlsls_add_mpi_test(test_zalesak SOURCES validation/test_zalesak.cpp)
target_compile_definitions(test_zalesak PRIVATE MLSLS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# The single vortex runs inputs/validation/single_vortex.opts (T = 8, 128^2) likewise.
mlsls_add_mpi_test(test_single_vortex SOURCES validation/test_single_vortex.cpp)
target_compile_definitions(test_single_vortex PRIVATE MLSLS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The program as a user runs it: bad input must fail with a message naming the cause.
add_subdirectory(cli)
# ParaView opens what we write (skipped where pvpython is not installed).
add_subdirectory(paraview)
mlsls_add_mpi_test(test_static_drop SOURCES validation/test_static_drop.cpp)
# The inviscid mode-2 drop runs inputs/validation/oscillating_drop_2d.opts from the source tree.
mlsls_add_mpi_test(test_oscillating_drop SOURCES validation/test_oscillating_drop.cpp)
target_compile_definitions(test_oscillating_drop PRIVATE MLSLS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# The capillary waves run inputs/validation/capillary_wave_{,viscous_}2d.opts from the source tree.
mlsls_add_mpi_test(test_capillary_wave SOURCES validation/test_capillary_wave.cpp)
target_compile_definitions(test_capillary_wave PRIVATE MLSLS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# A water drop translating through air: the gas keeps its own tangential velocity.
mlsls_add_mpi_test(test_translating_drop SOURCES validation/test_translating_drop.cpp)
# Hysing's rising bubble (case 1, h = 1/40) runs inputs/validation/rising_bubble_case1.opts.
mlsls_add_mpi_test(test_rising_bubble SOURCES validation/test_rising_bubble.cpp)
target_compile_definitions(test_rising_bubble PRIVATE MLSLS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# Soap-film equilibria: the default scene's Plateau junctions (inputs/four_bubbles_2d.opts)
# and the double bubbles (inputs/validation/double_bubble_2d.opts), each run to t = 3 s at
# 128^2: about 8 minutes on 1 rank here, so the timeout is raised from 10 to 30 minutes.
# The four bubbles with water's tension and air's viscosity run inputs/four_bubbles_2d.opts.
mlsls_add_mpi_test(test_foam_collision SOURCES validation/test_foam_collision.cpp)
target_compile_definitions(test_foam_collision PRIVATE MLSLS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
mlsls_add_mpi_test(test_foam SOURCES validation/test_foam.cpp RANKS 1 2)
target_compile_definitions(test_foam PRIVATE MLSLS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_tests_properties(test_foam.np1 test_foam.np2 PROPERTIES TIMEOUT 1800)
mlsls_add_mpi_test(test_foam_3d SOURCES validation/test_foam_3d.cpp RANKS 1 2)
target_compile_definitions(test_foam_3d PRIVATE MLSLS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_tests_properties(test_foam_3d.np1 test_foam_3d.np2 PROPERTIES TIMEOUT 3600)
# Two 3D bubbles meeting head-on keep their volumes (32^3, about 100 steps).
mlsls_add_mpi_test(test_collision_3d SOURCES validation/test_collision_3d.cpp)
