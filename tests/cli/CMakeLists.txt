# mlsls as a user runs it, on 2 ranks: bad input fails with a message naming the cause.
set(RUN ${MLSLS_MPIEXEC} ${MLSLS_MPIEXEC_FLAGS} -n 2 $<TARGET_FILE:mlsls>)
set(EXPECT bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.sh)
set(CLI_DIR ${CMAKE_CURRENT_BINARY_DIR})
file(WRITE ${CLI_DIR}/malformed.opts "-dim two\n")
file(WRITE ${CLI_DIR}/bad_spheres.csv "0.3,0.3,0.1\n0.5,0.5\n")

function(mlsls_cli_error name regex)
  add_test(NAME cli.${name} COMMAND ${EXPECT} "${regex}" ${RUN} -output_dir ${CLI_DIR}/out_${name} ${ARGN})
endfunction()

mlsls_cli_error(dimension_out_of_range "-dim: must be 2 or 3" -dim 4)
mlsls_cli_error(negative_size "-grid_cells: need at least 4" -grid_cells -5)
mlsls_cli_error(zero_cells "-grid_cells: need at least 4" -grid_cells 0)
mlsls_cli_error(unknown_option "unknown or unused option -grdi_cells" -grdi_cells 64)
mlsls_cli_error(missing_options_file "nothere.opts" -options_file ${CLI_DIR}/nothere.opts)
mlsls_cli_error(malformed_options_file "-dim: 'two' is not a number"
                -options_file ${CLI_DIR}/malformed.opts)
mlsls_cli_error(malformed_value "-cfl: 'abc' is not a number" -cfl abc)
mlsls_cli_error(option_of_another_scene "apply to -scene random_pack only" -scene_bubbles 50)
mlsls_cli_error(vortex_in_3d "single_vortex: 2D only" -dim 3 -grid_cells 16
                -prescribed_velocity single_vortex)
mlsls_cli_error(missing_sphere_file "cannot open '.*nothere.csv'" -scene primitives
                -scene_sphere_file ${CLI_DIR}/nothere.csv)
mlsls_cli_error(malformed_sphere_file "bad_spheres.csv:2: expected" -scene primitives
                -scene_sphere_file ${CLI_DIR}/bad_spheres.csv)
mlsls_cli_error(scene_outside_domain "sphere 1 of -scene_spheres falls outside the domain"
                -scene primitives -scene_spheres 0.95,0.5,0.1)
mlsls_cli_error(sphere_cuts_count "-scene_sphere_cuts: need 2.dim = 4 values per box" -scene primitives
                -scene_spheres 0.5,0.75,0.15 -scene_sphere_cuts 0.475,0.6,0.525)
mlsls_cli_error(sphere_cut_outside_domain "-scene_sphere_cuts: box 1 .* falls outside the domain"
                -scene primitives -scene_spheres 0.5,0.75,0.15 -scene_sphere_cuts 0.475,0.6,0.525,1.2)
mlsls_cli_error(overlapping_bubbles "overlap" -scene primitives -scene_spheres 0.4,0.5,0.1,0.45,0.5,0.1)
mlsls_cli_error(missing_restart "-restart: cannot open" -restart ${CLI_DIR}/nothere.h5)
mlsls_cli_error(flow_and_prescribed "-flow: the flow solver and -prescribed_velocity exclude"
                -flow -prescribed_velocity solid_rotation)
mlsls_cli_error(flow_without_tracking "-flow \\(on by default\\): surface tension needs the curvature" -flow
                -tracking 0)
mlsls_cli_error(sphere_mode_not_whole "-scene_sphere_mode: need n,epsilon with a whole n" -scene primitives
                -scene_spheres 0.5,0.5,0.1 -scene_sphere_mode 2.5,0.05)
mlsls_cli_error(curvature_radius_range "-curvature_mls_radius: must lie in \\[1, 6\\] cells" -flow
                -curvature_mls_radius 0.5)
mlsls_cli_error(settle_tolerance_range "-tracking_settle_tolerance: must lie in \\[0, 0.1\\] cells"
                -tracking_settle_tolerance -1)
mlsls_cli_error(volume_control_range "-volume_control_steps: must be 0 \\(off\\) or lie in \\[5, 10000\\] steps"
                -volume_control_steps 2)
mlsls_cli_error(volume_control_damping_range "-volume_control_damping: must lie in \\[0.7, 20\\]"
                -volume_control_damping 0.5)
# A relative -scene_sphere_file in an options file is found beside that file from any working
# directory (the inputs/ scenes name their CSV so).
file(WRITE ${CLI_DIR}/scene_files/spheres.csv "x,y,r,phase\n0.5,0.5,0.2,liquid\n")
file(WRITE ${CLI_DIR}/scene_files/relative.opts
     "-scene primitives\n-scene_sphere_file spheres.csv\n-grid_cells 16\n-flow 0\n")
add_test(NAME cli.sphere_file_beside_options_file
         COMMAND ${RUN} -options_file ${CLI_DIR}/scene_files/relative.opts -output_dir
                 ${CLI_DIR}/out_sphere_file_beside_options_file
         WORKING_DIRECTORY ${CLI_DIR})
set_tests_properties(cli.sphere_file_beside_options_file PROPERTIES
                     PASS_REGULAR_EXPRESSION "16 x 16, h = [0-9.e-]+ m, 2 regions"
                     FAIL_REGULAR_EXPRESSION "error")
# PETSc's solve-time viewers of the pressure KSP are options like any other (KSPSolve reads
# them after the check for unused options).
add_test(NAME cli.pressure_converged_reason
         COMMAND ${RUN} -output_dir ${CLI_DIR}/out_converged_reason -max_steps 1 -output_every 0
                 -pressure_ksp_converged_reason)
set_tests_properties(cli.pressure_converged_reason PROPERTIES
                     PASS_REGULAR_EXPRESSION "Linear pressure_ solve converged due to CONVERGED_"
                     FAIL_REGULAR_EXPRESSION "error")
# mlsls-bench pressure passes -pressure_* options to every solver after its own: one CG
# iteration cannot reach rtol, so the row reports the solve's DIVERGED_ITS.
add_test(NAME cli.bench_pressure_options
         COMMAND ${MLSLS_MPIEXEC} ${MLSLS_MPIEXEC_FLAGS} -n 2 $<TARGET_FILE:mlsls-bench> pressure
                 -dim 2 -grid_cells 32 -solvers boomeramg -pressure_ksp_max_it 1)
set_tests_properties(cli.bench_pressure_options PROPERTIES
                     PASS_REGULAR_EXPRESSION "DIVERGED_ITS")
# mlsls-bench foam refuses a settling window that ends before it starts.
add_test(NAME cli.bench_foam_times
         COMMAND ${EXPECT} "-average_from and the collision \\(t = 1 s\\) must come before -end_time"
                 ${MLSLS_MPIEXEC} ${MLSLS_MPIEXEC_FLAGS} -n 2 $<TARGET_FILE:mlsls-bench> foam
                 -cases plateau -average_from 3 -end_time 2)
# Failures mid-run name the step and the stage, and write the last good state first.
mlsls_cli_error(zero_time_step "step 1, stage time_step: dt = 0.000000 s from the gas-gas film capillary limit.*wrote the last good state \\(step 0"
                -flow -surface_tension 1e308 -max_steps 3)
mlsls_cli_error(diverged_pressure_solve "step 1, stage projection: pressure solve diverged: DIVERGED_NANORINF.*wrote the last good state \\(step 0"
                -flow -gas_density 1e-300 -max_steps 3)

add_test(NAME cli.failed_runs_leave_output_untouched
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/untouched_output.sh ${MLSLS_MPIEXEC}
                 ${MLSLS_MPIEXEC_FLAGS} -n 2 -- $<TARGET_FILE:mlsls>)
# -help exits 0 and lists every option of the brief with its unit.
add_test(NAME cli.help_lists_options_with_units
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_help.sh ${RUN} -help)
