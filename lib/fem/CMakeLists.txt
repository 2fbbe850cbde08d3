# Explicit hex8 FEM: the shared solid kernel and its effects, mass-point contact, plate damage.
shard_library(fem
  SOURCES hex8.cpp solid.cpp fem_elastic.cpp plasticity.cpp eos.cpp artificial_viscosity.cpp hourglass.cpp
          erosion.cpp surface.cpp masspoint_contact.cpp fem_contact.cpp inference.cpp plate.cpp
          plate_io.cpp
  DEPS shard_engine shard_dem shard_io)
