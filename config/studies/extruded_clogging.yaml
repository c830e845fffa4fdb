description: Flat against extruded sieves at 60, 75 and 90 deg, all shapes and particle counts; the particles lodged in apertures at the end, and what they cost in passed and retained %.
kind: compare
motivation: >-
  Section 5.2, third recommendation: the extruded sieves may clog ("the extruded sieve designs
  made it extremely difficult for particles to pass back", Section 4.2). How many particles are
  lodged in apertures at the end, how that grows with the particle count, and what it costs.
  The baseline's own cases at these cells (one seed; no case is added): `lodged_count` and
  `lodged_oversize_count` are counted from each case's final positions.
stages: [preliminary]
# the baseline's own cases are what it reads (its overlay only narrows the grid): its seeds on
# purpose, so that no case is added (on seeds of its own it ran 72, every cell `unchanged`)
paired: true
config:
  preliminary:
    sieve_configs: [flat, extruded]
    stroke_angles_deg: [60, 75, 90]
    render_case: {shape: square, sieve_config: extruded, n_particles: 1800, stroke_angle_deg: 90}
