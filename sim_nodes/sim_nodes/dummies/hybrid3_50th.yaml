# Hybrid III 50th percentile male ATD in the sagittal plane (arms and legs lumped per side pair).
# SI units.  Every value is {value, tag, source or reason}:
#   published  a number of a cited source; "checked: false" = recalled from that source, which
#              could not be opened when this file was written (verify before quoting it)
#   assumed    a modelling choice from anthropometry, with the reason
# Frame: the dummy in its reference seated posture on a flat, horizontal, rigid seat against a
# vertical back line: x forward of the back line, z up from the seat surface, metres; every
# segment has pitch 0 in this posture (torso, neck, head and upper arms upright, forearms and
# thighs horizontal, lower legs vertical).  A segment's body-fixed point is its reference point
# minus its CG.
format: rigtwin-dummy/1
name: hybrid3_50th
description: Hybrid III 50th male (49 CFR 572 subpart E), 10 segments, 9 hinges, sagittal plane
total_mass_kg:
  value: 78.2
  tag: published
  source: "49 CFR 572 subpart E Hybrid III 50th male, 172.3 lb (FTSS/Humanetics user manual weight table)"
  checked: false
segments:
  head:
    mass_kg: {value: 4.54, tag: published, source: "Hybrid III head assembly 10.0 lb (49 CFR 572.32 head drop test specimen; Humanetics 50th male weight table)", checked: false}
    cg_m: {value: [0.117, 0.735], tag: assumed, reason: "head CG ~17 mm ahead of and ~35 mm above the occipital condyle (Hybrid III head drawings: CG anterior-superior of the OC pin)"}
    pitch_inertia_kgm2: {value: 0.0240, tag: published, source: "Kaleps & Whitestone, Hybrid III geometrical and inertial properties, SAE 880638 (1988): head Iyy 0.024 kg m2", checked: false}
    shapes:
      head: {type: ellipse, centre_m: [0.117, 0.760], semi_axes_m: [0.100, 0.124], tag: assumed, reason: "head 196 mm long, top at the 884 mm sitting height"}
  neck:
    mass_kg: {value: 1.54, tag: published, source: "Hybrid III neck assembly 3.4 lb (Humanetics 50th male weight table)", checked: false}
    cg_m: {value: [0.095, 0.645], tag: assumed, reason: "midway between the neck's two pins"}
    pitch_inertia_kgm2: {value: 0.0020, tag: assumed, reason: "solid cylinder 110 mm long, 85 mm diameter (m(3r^2+L^2)/12)"}
  upper_torso:
    mass_kg: {value: 17.19, tag: published, source: "Hybrid III upper torso assembly 37.9 lb (Humanetics 50th male weight table)", checked: false}
    cg_m: {value: [0.115, 0.440], tag: assumed, reason: "mid-chest: half the 229 mm chest depth ahead of the back line, mid-height of the thorax"}
    pitch_inertia_kgm2: {value: 0.200, tag: published, source: "Kaleps & Whitestone SAE 880638: upper torso Iyy ~0.2 kg m2", checked: false}
    shapes:
      back: {type: ellipse, centre_m: [0.100, 0.440], semi_axes_m: [0.100, 0.170], tag: assumed, reason: "thorax profile touching the back line; 340 mm tall"}
      chest: {type: ellipse, centre_m: [0.115, 0.430], semi_axes_m: [0.115, 0.150], tag: assumed, reason: "229 mm chest depth"}
  lower_torso:
    mass_kg: {value: 3.0, tag: assumed, reason: "part of the published 23.04 kg (50.8 lb) lower torso assembly: abdomen insert and lumbar-thorax adaptor; the split is not published"}
    cg_m: {value: [0.110, 0.270], tag: assumed, reason: "between the lumbar top and the thoracic joint"}
    pitch_inertia_kgm2: {value: 0.020, tag: assumed, reason: "block 220 x 60 mm of 3 kg (m(a^2+c^2)/12, about the CG)"}
  lumbar_spine:
    mass_kg: {value: 1.2, tag: assumed, reason: "curved elastomer column with its cable and end plates (part of the lower torso assembly; not published separately)"}
    cg_m: {value: [0.100, 0.195], tag: assumed, reason: "mid-height of the column"}
    pitch_inertia_kgm2: {value: 0.0012, tag: assumed, reason: "rod 100 mm long (mL^2/12)"}
  pelvis:
    mass_kg: {value: 18.84, tag: assumed, reason: "balance of the published 23.04 kg lower torso assembly after the lumbar spine and lower torso above (pelvis bone, flesh, hip joints)"}
    cg_m: {value: [0.115, 0.110], tag: assumed, reason: "near and slightly behind/above the H-point (pelvis casting and buttock flesh)"}
    pitch_inertia_kgm2: {value: 0.180, tag: published, source: "Kaleps & Whitestone SAE 880638: lower torso (pelvis) Iyy ~0.18 kg m2", checked: false}
    shapes:
      buttocks: {type: ellipse, centre_m: [0.130, 0.070], semi_axes_m: [0.130, 0.070], tag: assumed, reason: "buttock flesh touching the seat surface (z = 0) and the back line (x = 0) in the reference posture"}
  upper_arms:
    mass_kg: {value: 4.00, tag: published, source: "Hybrid III upper arm 4.4 lb each (Humanetics 50th male weight table), both arms", checked: false}
    cg_m: {value: [0.089, 0.393], tag: assumed, reason: "43 % of the shoulder-elbow pivot distance below the shoulder (anthropometric CG ratio)"}
    pitch_inertia_kgm2: {value: 0.026, tag: assumed, reason: "two rods 280 mm between pivots (mL^2/12 each)"}
  forearms:
    mass_kg: {value: 4.56, tag: published, source: "Hybrid III lower arm 3.77 lb + hand 1.25 lb each (Humanetics 50th male weight table), both arms", checked: false}
    cg_m: {value: [0.261, 0.235], tag: assumed, reason: "forearm CG 120 mm and hand CG 327 mm from the elbow, mass-weighted"}
    pitch_inertia_kgm2: {value: 0.058, tag: assumed, reason: "forearm rod 250 mm and hand block 180 mm about the combined CG, both arms"}
    shapes:
      forearm: {type: ellipse, centre_m: [0.220, 0.235], semi_axes_m: [0.160, 0.035], tag: assumed, reason: "forearm profile 70 mm deep"}
  thighs:
    mass_kg: {value: 11.98, tag: published, source: "Hybrid III upper leg 13.2 lb each (Humanetics 50th male weight table), both legs", checked: false}
    cg_m: {value: [0.330, 0.093], tag: assumed, reason: "46 % of the hip-knee distance from the hip"}
    pitch_inertia_kgm2: {value: 0.120, tag: assumed, reason: "two solid ellipsoids 420 x 150 mm (m(a^2+c^2)/5 each)"}
    shapes:
      thigh: {type: ellipse, centre_m: [0.350, 0.075], semi_axes_m: [0.220, 0.075], tag: assumed, reason: "thigh flesh on the seat surface, 150 mm thigh clearance"}
  lower_legs:
    mass_kg: {value: 11.35, tag: assumed, reason: "balance of the published 78.2 kg total after the published segments above (lower legs with knees and feet, both legs)"}
    cg_m: {value: [0.570, -0.140], tag: assumed, reason: "lower leg CG 180 mm below the knee, the foot's 40 mm ahead of the ankle, mass-weighted"}
    pitch_inertia_kgm2: {value: 0.140, tag: assumed, reason: "two rods 417 mm knee-ankle plus the feet about the combined CG"}
    shapes:
      foot: {type: ellipse, centre_m: [0.600, -0.370], semi_axes_m: [0.130, 0.023], tag: assumed, reason: "shoe sole 260 mm long touching the floor at z = -0.393"}
joints:
  # every hinge: a point in the reference posture (both segments' body points), the range of
  # motion as the relative pitch of `to` over `from` from the reference posture, a linear
  # rotational stiffness, Coulomb friction, and a penalty stiffness on the separation
  neck_head:
    from: neck
    to: head
    point_m: {value: [0.100, 0.700], tag: assumed, reason: "occipital condyle pin, 184 mm below the head top"}
    range_deg: {value: [-60.0, 80.0], tag: published, source: "49 CFR 572.33 neck flexion/extension corridors: 64-78 deg flexion and 81-106 deg extension of the whole neck (split between two hinges)", checked: false}
    stiffness_nmprad: {value: 160.0, tag: published, source: "49 CFR 572.33: 88-108 N m at 64-78 deg of neck flexion (~80 N m/rad for the whole neck; two hinges in series, 160 each)", checked: false}
    friction_nm: {value: 0.0, tag: assumed, reason: "rubber neck: no Coulomb friction"}
  neck_base:
    from: upper_torso
    to: neck
    point_m: {value: [0.090, 0.590], tag: assumed, reason: "neck bracket on the thoracic spine, 77 mm above the shoulder pivot"}
    range_deg: {value: [-60.0, 80.0], tag: published, source: "as neck_head", checked: false}
    stiffness_nmprad: {value: 160.0, tag: published, source: "as neck_head", checked: false}
    friction_nm: {value: 0.0, tag: assumed, reason: "rubber neck"}
  thoracic:
    from: lower_torso
    to: upper_torso
    point_m: {value: [0.100, 0.300], tag: assumed, reason: "lumbar-thorax adaptor at the base of the rib cage"}
    range_deg: {value: [-2.0, 2.0], tag: assumed, reason: "the Hybrid III thoracic spine is a rigid steel spine box: a stiff hinge stands for the bolted joint"}
    stiffness_nmprad: {value: 2.0e+4, tag: assumed, reason: "bolted steel joint (rigid next to the lumbar column)"}
    friction_nm: {value: 0.0, tag: assumed, reason: "bolted"}
  lumbar_top:
    from: lumbar_spine
    to: lower_torso
    point_m: {value: [0.100, 0.240], tag: assumed, reason: "upper end plate of the lumbar column"}
    range_deg: {value: [-20.0, 30.0], tag: assumed, reason: "half of the column's bending range of motion (the column bends at both ends)"}
    stiffness_nmprad: {value: 400.0, tag: assumed, reason: "lumbar column bending stiffness ~200 N m/rad overall (two hinges in series); no published Hybrid III 50th lumbar flexion corridor in Part 572 E"}
    friction_nm: {value: 0.0, tag: assumed, reason: "elastomer column"}
  lumbar:
    from: pelvis
    to: lumbar_spine
    load_cell: true
    point_m: {value: [0.100, 0.150], tag: assumed, reason: "lumbar load cell on top of the pelvis casting, 64 mm above the H-point"}
    range_deg: {value: [-20.0, 30.0], tag: assumed, reason: "as lumbar_top"}
    stiffness_nmprad: {value: 400.0, tag: assumed, reason: "as lumbar_top"}
    friction_nm: {value: 0.0, tag: assumed, reason: "elastomer column"}
  shoulders:
    from: upper_torso
    to: upper_arms
    point_m: {value: [0.089, 0.513], tag: published, source: "Hybrid III 50th seated dimensions: shoulder pivot 513 mm above the seat, 89 mm ahead of the back line (49 CFR 572 subpart E external dimensions)", checked: false}
    range_deg: {value: [-60.0, 180.0], tag: assumed, reason: "shoulder yoke and clevis free over the seated motion"}
    stiffness_nmprad: {value: 0.0, tag: assumed, reason: "joints set at 1 g: friction only"}
    friction_nm: {value: 17.0, tag: assumed, reason: "1 g setting: the friction holds the straightened arm (8.56 kg at ~0.2 m) against gravity"}
  elbows:
    from: upper_arms
    to: forearms
    point_m: {value: [0.089, 0.235], tag: assumed, reason: "elbow pivot 34 mm above the 201 mm elbow rest height (Hybrid III seated dimension)"}
    range_deg: {value: [-60.0, 90.0], tag: assumed, reason: "elbow from 30 deg to 180 deg included angle (forearm flexes up)"}
    stiffness_nmprad: {value: 0.0, tag: assumed, reason: "1 g setting"}
    friction_nm: {value: 7.7, tag: assumed, reason: "1 g setting: 4.56 kg at 0.172 m"}
  hips:
    from: pelvis
    to: thighs
    point_m: {value: [0.138, 0.086], tag: published, source: "Hybrid III 50th seated dimensions: H-point 86 mm above the seat, 138 mm ahead of the back line", checked: false}
    range_deg: {value: [-45.0, 30.0], tag: assumed, reason: "femur ball in its pelvis socket over the seated motion; stops on the pelvis flesh"}
    stiffness_nmprad: {value: 0.0, tag: assumed, reason: "1 g setting"}
    friction_nm: {value: 22.0, tag: assumed, reason: "1 g setting: 11.98 kg at 0.19 m"}
  knees:
    from: thighs
    to: lower_legs
    point_m: {value: [0.555, 0.100], tag: assumed, reason: "knee pivot 37 mm behind the 592 mm buttock-knee length, 493 mm above the floor"}
    range_deg: {value: [-60.0, 90.0], tag: assumed, reason: "knee from 30 deg flexion to fully extended"}
    stiffness_nmprad: {value: 0.0, tag: assumed, reason: "1 g setting"}
    friction_nm: {value: 21.0, tag: assumed, reason: "1 g setting: 11.35 kg at 0.19 m"}
floor_z_m: {value: -0.393, tag: published, source: "Hybrid III 50th seated dimensions: knee pivot height 493 mm above the heel point", checked: false}
penalty:
  stiffness_npm: {value: 2.0e+7, tag: assumed, reason: "penalty on a hinge's separation: 0.1 mm at 2 kN (MUSIAC: every constrained DOF has a stiffness); NOT stiff next to the spine's axial path: in series it sets the torso's bounce on the pelvis, and drop-3m05-articulated's lumbar peak falls 9 % with every hinge's penalty x2, to 7.8 kN only past x64 (scripts/articulated_sensitivity.py); it stands for the lumbar column's axial stiffness, not published in the sources used"}
  damping_nspm: {value: 2.0e+3, tag: assumed, reason: "~5 % of critical on the lightest segment pair at that stiffness"}
helmet:
  mass_kg: {value: 1.36, tag: published, source: "HGU-55/P flight helmet ~3 lb (AFRL VDT study configuration; helmet datasheet)", checked: false}
  cg_m: {value: [0.110, 0.800], tag: assumed, reason: "shell centre ~65 mm above the head CG"}
  pitch_inertia_kgm2: {value: 0.012, tag: assumed, reason: "thin shell of 1.36 kg, radius ~0.13 m (2/3 m r^2, about its CG ~0.5 of that)"}
