# The vertical-tube rig before the deflector was placed by the thesis's evidence: a free 100 x 100 mm deflector centred on the tube axis
# at the sieve's mid-height (its lower edge 50 mm down the 45 deg slope from there).
geometry:
  tube_rig:
    deflector_mm: [100.0, 100.0]
    deflector_lower_edge_mm: [35.35533905932738, -35.35533905932738]
