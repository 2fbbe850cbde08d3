# Two FEM bodies in contact for the MPI tests (tests/mpi, docs/parallel.md): a 1 mm Al 6061-T6
# sphere at 800 m/s onto a 12 x 3 x 1 mm plate, struck on its centre, so that the slab boundary
# of two ranks (x = 0) runs through the contact: node-to-face pairs of both bodies, elements
# eroded under the sphere and the faces they uncover act across it, and each rank holds a part
# of the plate (its slab and a halo of about 2 mm).
version: 1
name: mpi_fem_contact
materials:
  al: {library: Al6061-T6}
bodies:
  - name: plate
    method: fem
    material: al
    shape: {type: box, min: [-6 mm, -1.5 mm, -1 mm], max: [6 mm, 1.5 mm, 0]}
    spacing: 0.25 mm
  - name: ball
    method: fem
    material: al
    shape: {type: sphere, center: [0.05 mm, 0.1 mm, 0.53 mm], radius: 0.5 mm}
    spacing: 0.125 mm
    velocity: [0, 0, -800 m/s]
effects: auto
run:
  t_end: 1.5 us
  dt_safety: 0.5
  output_every: 0.25 us
