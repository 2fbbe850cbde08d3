# The case shard is timed on against LAMMPS's BPM impact example scaled by 3
# (shared peer benchmarks; docs/benchmarks.md, "Against LAMMPS BPM, side by side"): a 1.6 mm
# radius Al sphere at 5 km/s onto a 10 x 10 x 1.6 mm Al plate, both fcc at 0.1 mm (about
# 253 000 particles and 1.46 M bonds, the geometry of tests/bench/bench_dem.cpp), to 0.4 us.
version: 1
name: peer-impact
materials:
  al: {library: Al6061-T6}
bodies:
  - name: plate
    method: dem
    material: al
    lattice: fcc
    shape: {type: box, min: [-5 mm, -5 mm, -1.6 mm], max: [5 mm, 5 mm, 0]}
    spacing: 0.1 mm
  - name: sphere
    method: dem
    material: al
    lattice: fcc
    shape: {type: sphere, center: [0, 0, 1.7 mm], radius: 1.6 mm}
    spacing: 0.1 mm
    velocity: [0, 0, -5 km/s]
effects: auto
run:
  t_end: 0.4 us
  dt_safety: 0.5
