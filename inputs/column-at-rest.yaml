# A confined column of pellets settling under its own weight (YAML form of an options file:
# run with -options_file_yaml). Frictionless walls, damped: the stress at rest is
# sigma_v = rho g depth, sigma_h = nu/(1-nu) sigma_v.
scene_type: column
scene_dim: 2
column_length: 0.2
column_height: 0.5
column_domain_length: 0.2
column_right_wall: true
particle_spacing: 0.01
wall_condition: free_slip
time_damping: 250
time_end: 0.3
output_dir: out/column-at-rest
output_series_every: 50
output_progress_every: 1000
