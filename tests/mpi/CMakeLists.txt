# MPI tests: each program runs under mpirun at 1, 2, 3 and 4 ranks (label mpi; oversubscribed
# on a 2-core machine).
set(SHARD_MPI_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")

function(shard_mpi_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest shard_warnings)
  target_compile_definitions(${name} PRIVATE SHARD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             SHARD_BINARY_DIR="${PROJECT_BINARY_DIR}")
  foreach(ranks 1 2 3 4)
    add_test(NAME ${name}_np${ranks}
             COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe ${MPIEXEC_NUMPROC_FLAG} ${ranks} $<TARGET_FILE:${name}>
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(${name}_np${ranks} PROPERTIES LABELS mpi ENVIRONMENT "${SHARD_MPI_ENV}" TIMEOUT 300)
  endforeach()
endfunction()

shard_mpi_test(mpi_decomposition SOURCES decomposition_identical.cpp DEPS shard_parallel shard_effects)

# The real tools, started under mpirun by the test itself.
function(shard_tool_ranks_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;TOOLS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE shard_io GTest::gtest_main shard_warnings)
  target_compile_definitions(${name} PRIVATE SHARD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             SHARD_BINARY_DIR="${PROJECT_BINARY_DIR}"
                                             SHARD_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(${name} ${ARG_TOOLS})
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES LABELS mpi ENVIRONMENT "${SHARD_MPI_ENV}" TIMEOUT 300)
endfunction()

shard_tool_ranks_test(mpi_impact_ranks SOURCES impact_ranks.cpp TOOLS shard-impact shard-discretize)
shard_tool_ranks_test(mpi_plate_ranks SOURCES plate_ranks.cpp TOOLS shard-plate shard-discretize)
shard_tool_ranks_test(mpi_couple_ranks SOURCES couple_ranks.cpp TOOLS shard-couple shard-discretize)
