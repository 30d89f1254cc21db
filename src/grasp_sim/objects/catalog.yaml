# Baufix-like toy parts and aggregates, built from primitives (grasp_sim/catalog.py).
# Units: metres, kilograms per cubic metre, radians. Frames: an object's origin is the
# centre of its footprint on the table; x along its length, z up.
# Materials: density, Coulomb friction coefficient, spinning (torsional) friction, colour.
materials:
  beech: {density: 700.0, lateral_friction: 0.5, spinning_friction: 0.001, rgba: [0.85, 0.65, 0.40, 1.0]}
  red_plastic: {density: 1050.0, lateral_friction: 0.4, spinning_friction: 0.001, rgba: [0.85, 0.10, 0.10, 1.0]}
  yellow_plastic: {density: 1050.0, lateral_friction: 0.4, spinning_friction: 0.001, rgba: [0.95, 0.80, 0.10, 1.0]}
  blue_plastic: {density: 1050.0, lateral_friction: 0.4, spinning_friction: 0.001, rgba: [0.10, 0.25, 0.85, 1.0]}
  green_plastic: {density: 1050.0, lateral_friction: 0.4, spinning_friction: 0.001, rgba: [0.10, 0.60, 0.20, 1.0]}
  steel: {density: 7850.0, lateral_friction: 0.4, spinning_friction: 0.001, rgba: [0.55, 0.57, 0.60, 1.0]}

# A ledge: holes at a pitch of 25 mm, 22 mm wide, 10 mm thick, square holes of 12 mm.
ledge: {pitch: 0.025, width: 0.022, thickness: 0.010, hole: 0.012}

objects:
  ledge_3:
    description: wooden ledge with 3 holes
    parts:
      - {type: ledge, holes: 3, material: beech}
  ledge_5:
    description: wooden ledge with 5 holes
    parts:
      - {type: ledge, holes: 5, material: beech}
  ledge_7:
    description: wooden ledge with 7 holes
    parts:
      - {type: ledge, holes: 7, material: beech}
  cube:
    description: plastic cube, 25 mm
    parts:
      - {type: box, size: [0.025, 0.025, 0.025], xyz: [0, 0, 0.0125], material: yellow_plastic}
  nut:
    description: plastic nut block, 20 x 20 x 12 mm
    parts:
      - {type: box, size: [0.020, 0.020, 0.012], xyz: [0, 0, 0.006], material: blue_plastic}
  bolt:
    description: plastic bolt standing on its head (head 20 mm, shaft 7 x 30 mm)
    parts:
      - {type: cylinder, radius: 0.010, length: 0.008, xyz: [0, 0, 0.004], material: red_plastic}
      - {type: cylinder, radius: 0.0035, length: 0.030, xyz: [0, 0, 0.023], material: red_plastic}
  ledge_bolt:
    description: 7-hole ledge with a bolt and a nut in its end hole (centre of mass off the centre of area)
    parts:
      - {type: ledge, holes: 7, material: beech}
      - {type: cylinder, radius: 0.0035, length: 0.030, xyz: [0.075, 0, 0.025], material: red_plastic}
      - {type: cylinder, radius: 0.010, length: 0.008, xyz: [0.075, 0, 0.044], material: red_plastic}
      - {type: box, size: [0.020, 0.020, 0.012], xyz: [0.075, 0, 0.016], material: blue_plastic}
  ledge_bolt_5:
    description: 5-hole ledge with a bolt and a nut in its end hole (a smaller member of the ledge_bolt family)
    parts:
      - {type: ledge, holes: 5, material: beech}
      - {type: cylinder, radius: 0.0035, length: 0.030, xyz: [0.050, 0, 0.025], material: red_plastic}
      - {type: cylinder, radius: 0.010, length: 0.008, xyz: [0.050, 0, 0.044], material: red_plastic}
      - {type: box, size: [0.020, 0.020, 0.012], xyz: [0.050, 0, 0.016], material: blue_plastic}
  l_shape:
    description: L-shaped aggregate, a 5-hole ledge joined flat across the end of another
    parts:
      - {type: ledge, holes: 5, material: beech}
      - {type: ledge, holes: 5, xyz: [-0.050, 0.050, 0], rpy: [0, 0, 1.5707963267948966], material: beech}
  l_shape_short:
    description: L-shaped aggregate, a 3-hole ledge joined flat across the end of a 5-hole ledge
    parts:
      - {type: ledge, holes: 5, material: beech}
      - {type: ledge, holes: 3, xyz: [-0.050, 0.025, 0], rpy: [0, 0, 1.5707963267948966], material: beech}
  t_shape:
    description: T-shaped aggregate, a 5-hole ledge joined flat across the middle of a 7-hole ledge
    parts:
      - {type: ledge, holes: 7, material: beech}
      - {type: ledge, holes: 5, xyz: [0, 0.050, 0], rpy: [0, 0, 1.5707963267948966], material: beech}
  t_shape_short:
    description: T-shaped aggregate, a 3-hole ledge joined flat across the middle of a 7-hole ledge (a variant of t_shape)
    parts:
      - {type: ledge, holes: 7, material: beech}
      - {type: ledge, holes: 3, xyz: [0, 0.025, 0], rpy: [0, 0, 1.5707963267948966], material: beech}
  steel_bar:
    description: steel bar 140 x 20 x 15 mm, 330 g (heavy, like Kamon's metal parts; where it is held matters)
    parts:
      - {type: box, size: [0.140, 0.020, 0.015], xyz: [0, 0, 0.0075], material: steel}
  steel_bar_block:
    description: steel bar 140 x 20 x 15 mm with a steel block 20 x 20 x 20 mm on one end (393 g; centre of mass 10 mm off the bar's centre)
    parts:
      - {type: box, size: [0.140, 0.020, 0.015], xyz: [0, 0, 0.0075], material: steel}
      - {type: box, size: [0.020, 0.020, 0.020], xyz: [0.060, 0, 0.025], material: steel}
