# Bonded-particle DEM: bond topology, the bond and contact laws, failure, neighbour grid.
shard_library(dem
  SOURCES topology.cpp approach_bound.cpp bonds.cpp bond_failure.cpp neighbour_grid.cpp contact.cpp damping.cpp gravity.cpp
          inference.cpp shock.cpp
  DEPS shard_engine)
