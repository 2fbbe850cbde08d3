shard_library(core
  SOURCES units.cpp log.cpp model.cpp mpi_context.cpp exact_sum.cpp state_columns.cpp
  DEPS Eigen3::Eigen MPI::MPI_CXX)
