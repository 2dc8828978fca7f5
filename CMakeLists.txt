cmake_minimum_required(VERSION 3.13)

find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} /usr/share/cmake/deal.II)
deal_ii_initialize_cached_variables()

project(thrombosim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# scripts/test --sanitize: AddressSanitizer and UndefinedBehaviorSanitizer in a build of its own.
option(THROMBOSIM_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(THROMBOSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_program(CCACHE ccache)
if(CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE})
endif()

# The library: explicit source list (STYLE.md).
add_library(thrombosim_lib
  source/base/load_curve.cc
  source/base/interruption.cc
  source/base/text.cc
  source/base/time_integrator.cc
  source/base/time_stepper.cc
  source/base/time_loop.cc
  source/mesh/mesh_types.cc
  source/mesh/types/box.cc
  source/mesh/types/radial.cc
  source/mesh/types/annulus.cc
  source/mesh/types/quarter_annulus.cc
  source/mesh/types/quarter_cylinder.cc
  source/mesh/types/gmsh.cc
  source/mesh/types/vessel.cc
  source/mesh/vessel_mesh.cc
  source/materials/microsphere.cc
  source/materials/fibre_family.cc
  source/materials/reactive_fibre_parameters.cc
  source/materials/decoupled_neo_hookean.cc
  source/materials/transport_laws.cc
  source/materials/transport_laws/power_law.cc
  source/materials/transport_laws/holmes_mow.cc
  source/physics/mixture_material.cc
  source/assembly/discretisation.cc
  source/assembly/discretisation_tools.cc
  source/assembly/initial_state.cc
  source/assembly/boundary_conditions.cc
  source/assembly/boundary_condition_registry.cc
  source/assembly/boundary_conditions/displacement.cc
  source/assembly/boundary_conditions/pressure.cc
  source/assembly/boundary_conditions/fluid_pressure.cc
  source/assembly/boundary_conditions/concentration.cc
  source/assembly/boundary_conditions/solute_flux.cc
  source/assembly/boundary_conditions/fluid_flux.cc
  source/assembly/boundary_conditions/traction.cc
  source/assembly/mixture_assembler.cc
  source/assembly/mixture_assembler_matrix.cc
  source/assembly/wall_cell.cc
  source/solvers/block_preconditioner.cc
  source/solvers/field_layout.cc
  source/solvers/jacobian_check.cc
  source/solvers/jacobian_reuse.cc
  source/solvers/linear_solver.cc
  source/solvers/newton.cc
  source/solvers/trajectory.cc
  source/io/checkpoint.cc
  source/io/checkpoint_policy.cc
  source/io/checkpoint_folders.cc
  source/io/collective.cc
  source/io/fit_parameters.cc
  source/io/history_footprint.cc
  source/io/material_parameters.cc
  source/io/mesh_type_parameters.cc
  source/io/output_fields.cc
  source/io/output_fields/fibres.cc
  source/io/output_fields/fluxes.cc
  source/io/output_fields/jacobian.cc
  source/io/output_fields/nodal_values.cc
  source/io/output_fields/pressure_and_stress.cc
  source/io/output_files.cc
  source/io/parameters.cc
  source/io/parameter_declarations.cc
  source/io/parameter_sections.cc
  source/io/parameter_declarations_run.cc
  source/io/parameter_parsing.cc
  source/io/parameter_reference.cc
  source/io/parameter_visitors.cc
  source/io/reports.cc
  source/io/run_log.cc
  source/io/run_folder.cc
  source/io/solver_parameters.cc
  source/io/stages.cc
  source/io/tables.cc
  source/io/vtu_output.cc
  source/problems/analytic/common.cc
  source/problems/analytic/terzaghi.cc
  source/problems/analytic/linear_displacement_control.cc
  source/problems/analytic/permeation.cc
  source/problems/analytic/finite_strain_1d.cc
  source/problems/analytic/prestretched_tube.cc
  source/problems/meshes.cc
  source/problems/mixture_problem.cc
  source/problems/mixture_problem_checkpoint.cc
  source/problems/mixture_problem_steps.cc
  source/problems/mixture_system.cc
  source/problems/run.cc
  source/problems/run_checks.cc
  source/problems/material_point.cc
  source/problems/material_point_output.cc
  source/problems/fit.cc
  source/problems/fit_output.cc
)
target_include_directories(thrombosim_lib PUBLIC ${CMAKE_SOURCE_DIR}/include)
deal_ii_setup_target(thrombosim_lib)
# deal.II's Release flags are -O2 and more; keep our own warnings modest.
target_compile_options(thrombosim_lib PRIVATE -Wall)
# The optimiser of thrombosim fit (problems/fit.cc only; Debian's libceres-dev).
find_package(Ceres REQUIRED)
target_link_libraries(thrombosim_lib Ceres::ceres)
# The checkpoints record the program version (only this file: the others keep their flags).
set_source_files_properties(source/io/checkpoint.cc PROPERTIES
  COMPILE_DEFINITIONS THROMBOSIM_VERSION="${PROJECT_VERSION}")

add_executable(thrombosim app/main.cc)
target_link_libraries(thrombosim thrombosim_lib)
deal_ii_setup_target(thrombosim)
target_compile_definitions(thrombosim PRIVATE THROMBOSIM_VERSION="${PROJECT_VERSION}")

enable_testing()
find_package(GTest REQUIRED)
include(GoogleTest)

function(thrombosim_test name)
  add_executable(${name} tests/test_main.cc ${ARGN})
  target_link_libraries(${name} thrombosim_lib GTest::gtest)
  deal_ii_setup_target(${name})
  # Where the tests find the sources (examples) and the program (command-line tests).
  target_compile_definitions(${name} PRIVATE
    THROMBOSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    THROMBOSIM_BINARY="$<TARGET_FILE:thrombosim>")
  add_dependencies(${name} thrombosim)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

thrombosim_test(test_unit tests/unit/test_base.cc tests/unit/test_analytic.cc
  tests/unit/test_stages.cc tests/unit/test_time_loop.cc tests/unit/test_run_output.cc
  tests/unit/test_jacobian_check.cc tests/unit/test_newton.cc
  tests/unit/test_trajectory.cc)
thrombosim_test(test_materials tests/unit/test_microsphere.cc tests/unit/test_fibres.cc)
# The 45-direction data file of ../shared/data, copied into data/ so that a clone is complete.
target_compile_definitions(test_materials PRIVATE
  THROMBOSIM_SHARED_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
thrombosim_test(test_regression tests/regression/test_biphasic.cc
  tests/regression/test_jacobian_reuse.cc)
thrombosim_test(test_solutes tests/regression/test_solutes.cc tests/regression/test_regions.cc
  tests/regression/test_boundary_registry.cc tests/regression/test_output_fields.cc)
thrombosim_test(test_jacobian tests/jacobian/test_jacobian.cc)
# A permeability law registered from a test: its parameter, range check, flux and Jacobian
# (issue 26).
thrombosim_test(test_transport_laws tests/regression/test_transport_law_registry.cc)
thrombosim_test(test_cli tests/regression/test_cli.cc tests/regression/test_solvers.cc
  tests/regression/test_first_user.cc)
thrombosim_test(test_point tests/unit/test_point.cc)
thrombosim_test(test_thrombus tests/regression/test_thrombus.cc)
thrombosim_test(test_sensitivity tests/regression/test_sensitivity.cc)
# The occlusive venous thrombus on a coarse mesh: stages and MODEL.md section 8 (issue 11).
thrombosim_test(test_occlusive tests/regression/test_occlusive.cc)
# The venous wall: its law, its three-field cell kernel, the tube closed form (issue 11).
thrombosim_test(test_wall tests/unit/test_wall.cc tests/unit/test_wall_cell.cc
  tests/unit/test_vessel_mesh.cc tests/unit/test_mesh_types.cc tests/unit/test_discretisation.cc)
# The wall in the FE problem: closed-form tube, locking, Jacobian, Newton (issue 11).
thrombosim_test(test_wall_fe tests/regression/test_wall_fe.cc)

# Checkpoints and restart: kill -9, signals, damaged and foreign checkpoints, np = 1 and 2
# (issue 12).
thrombosim_test(test_restart tests/regression/test_restart.cc)
# Damaged inputs: zero crashes, zero hangs, one clear line per rejection (issue 12); each case
# its expected outcome, every accepted check followed by a one-step run (issue 30).
add_test(NAME fuzz_inputs
  COMMAND ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_inputs.py $<TARGET_FILE:thrombosim>
          ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/fuzz-test --jobs 4)
set_tests_properties(fuzz_inputs PROPERTIES TIMEOUT 900 PROCESSORS 2)

# A singleton (no mpirun) starts without OpenMPI's daemon and with a session folder of its own:
# 8 at once succeed; mpirun -np 2 unchanged (doc/performance.md, Start-up).
add_test(NAME singleton
  COMMAND ${CMAKE_COMMAND} -E env THROMBOSIM_BIN=$<TARGET_FILE:thrombosim>
          ${CMAKE_SOURCE_DIR}/tests/scripts/test_singleton.py ${CMAKE_BINARY_DIR}/singleton-test)
set_tests_properties(singleton PROPERTIES TIMEOUT 300 PROCESSORS 2)

# Formatting is part of the test suite (STYLE.md, habit 9).
add_test(NAME format COMMAND ${CMAKE_SOURCE_DIR}/scripts/check-format)
# No file over 600 lines and no function over 80 but the listed exceptions, which may only
# shrink (STYLE.md habit 13, doc/code_size.md).
add_test(NAME code_size
  COMMAND ${CMAKE_SOURCE_DIR}/tests/scripts/check_code_size.py ${CMAKE_SOURCE_DIR})

# Benchmarks: built with the project, run by scripts/bench, never by ctest.
add_executable(bench_consolidation bench/bench_consolidation.cc)
target_link_libraries(bench_consolidation thrombosim_lib)
target_compile_definitions(bench_consolidation PRIVATE THROMBOSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
deal_ii_setup_target(bench_consolidation)
add_test(NAME parameter_reference COMMAND ${CMAKE_SOURCE_DIR}/scripts/check-docs $<TARGET_FILE:thrombosim>)
# The parameters as they were before the restructuring of issue 26, compared by value (names,
# defaults, ranges, units) with the program's own listing: the restructuring changed nothing a
# parameter file can see.
add_test(NAME parameter_table_by_value COMMAND ${CMAKE_SOURCE_DIR}/tests/scripts/compare_parameter_tables.py
  ${CMAKE_SOURCE_DIR}/tests/data/parameters_before_issue26.md $<TARGET_FILE:thrombosim>)
# A parameter's default is written once, where its owner declares it (issue 26); the initial
# values that equal a default by coincidence are listed in
# tests/scripts/default_literal_exceptions.txt, which only shrinks.
add_test(NAME default_literals COMMAND ${CMAKE_SOURCE_DIR}/tests/scripts/check_default_literals.py
  ${CMAKE_SOURCE_DIR} $<TARGET_FILE:thrombosim>)
# scripts/setup in a copied checkout (a fake one: no packages, no build), and the examples'
# READMEs and comments against scripts/run and their parameter files.
add_test(NAME setup_moved_build COMMAND ${CMAKE_SOURCE_DIR}/tests/scripts/test_setup.sh)
add_test(NAME example_docs COMMAND ${CMAKE_SOURCE_DIR}/tests/scripts/test_example_docs.py ${CMAKE_SOURCE_DIR})

# The study scripts (Python 3, matplotlib from Debian): the sweep runner and the figures of the
# sensitivity study (quick mode), with the check that every panel is a real image.
add_test(NAME sweep
  COMMAND ${CMAKE_COMMAND} -E env THROMBOSIM_BIN=$<TARGET_FILE:thrombosim>
          ${CMAKE_SOURCE_DIR}/tests/scripts/test_sweep.py ${CMAKE_BINARY_DIR}/sweep-test)
# Every .vtu/.pvtu opened with VTK's own readers (python3-vtk9, what ParaView uses); interior
# values against probes.csv, Terzaghi's closed forms and the material-point driver.
add_test(NAME vtu
  COMMAND ${CMAKE_COMMAND} -E env THROMBOSIM_BIN=$<TARGET_FILE:thrombosim>
          ${CMAKE_SOURCE_DIR}/tests/scripts/test_vtu.py ${CMAKE_BINARY_DIR}/vtu-test)
set_tests_properties(vtu PROPERTIES TIMEOUT 300 PROCESSORS 2)
add_test(NAME figures
  COMMAND ${CMAKE_COMMAND} -E env THROMBOSIM_BIN=$<TARGET_FILE:thrombosim>
          sh -c "${CMAKE_SOURCE_DIR}/scripts/figures sensitivity --quick --jobs 2 --out ${CMAKE_BINARY_DIR}/figures-test && ${CMAKE_SOURCE_DIR}/scripts/check-figures ${CMAKE_BINARY_DIR}/figures-test/figures")
set_tests_properties(figures PROPERTIES TIMEOUT 300 PROCESSORS 2)
add_test(NAME thrombus_figures
  COMMAND ${CMAKE_COMMAND} -E env THROMBOSIM_BIN=$<TARGET_FILE:thrombosim>
          ${CMAKE_SOURCE_DIR}/tests/scripts/test_thrombus_figures.py ${CMAKE_BINARY_DIR}/thrombus-figures-test)
set_tests_properties(thrombus_figures PROPERTIES TIMEOUT 300)
# thrombosim fit: closed form, round trip, covariance, bad input (issue 13).
thrombosim_test(test_fit tests/regression/test_fit.cc)
