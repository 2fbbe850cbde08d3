# A coupled block for the MPI tests of shard-couple (tests/mpi/couple_ranks.cpp): a DEM
# cluster hits the DEM top layer of a block whose lower part is FEM, so that the first rows of
# elements under the impact convert into bonded particles. The block is twice as long in x as
# wide, with the impact on its centre line x = 0.8 mm, where the equal-count cut of particles
# and nodes into two slabs falls: ties, bonds, contacts and conversions cross the rank
# boundary. The cluster's bonds may fail (library failure stretch); the block's may not, so
# that the layer stays one body. `--set variant=b` ties a node lattice of s = h/2 through
# hybrids and support particles; `--set variant=a --set s=0.1mm --set seeds=1` ties hybrid
# mass points.
version: 1
name: mpi_couple
parameters:
  h: 0.1 mm          # element size
  s: 0.05 mm         # particle spacing
  seeds: 2           # conversion sub-grid per element edge (h / s for variants a and b)
  variant: c
  speed: 600 m/s
materials:
  block_al: {library: Al6061-T6, failure_stretch: null, conversion_strain: 0.02}
  cluster_al: {library: Al6061-T6}
bodies:
  - name: fem_block
    method: fem
    material: block_al
    shape: {type: box, min: [0, 0, 0], max: [1.6 mm, 0.8 mm, 0.5 mm]}
    spacing: $h
  - name: dem_layer
    method: dem
    material: block_al
    lattice: sc
    shape: {type: box, min: [0, 0, 0.5 mm], max: [1.6 mm, 0.8 mm, 0.7 mm]}
    spacing: $s
  - name: cluster
    method: dem
    material: cluster_al
    lattice: sc
    shape: {type: sphere, center: [0.8 mm, 0.4 mm, 0.92 mm], radius: 0.2 mm}
    spacing: $s
    velocity: [0, 0, -$speed]
coupling:
  - name: layer
    fem: fem_block
    dem: dem_layer
    variant: $variant
    conversion: {seeds: $seeds}
tracers:
  - {name: under_impact, position: [0.8 mm, 0.4 mm, 0.45 mm], body: fem_block}
  - {name: layer_edge, position: [1.2 mm, 0.4 mm, 0.6 mm], body: dem_layer}
effects: auto
run:
  t_end: 0.3 us
  dt_safety: 0.5
  output_every: 0.05 us
