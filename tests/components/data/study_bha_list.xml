<!-- The vibration-assisted study's BHA written as a Bha tool list from the bit up: the same 28 m of
     8 in x 2-13/16 in collar, near-bit stabilizer at 1 m, string stabilizer at 10 m (both ideal pins),
     pinned bit and top, axial DOFs, mud drag and the three contact points of study_bha_multispan.xml.
     models/vibration_assisted_drilling.xml uses this list; it is frozen here as the test's reference
     (tests/components/bha_axial_drag_test.cc). -->
  <component id="bha" type="Bha" wob="WOB" mud_density="mud_density" hole_diameter="D_hole" planes="2" modes="NM"
             damping_ratio="0.01" element_length="0.25" mud_viscous_drag="10" drag_coefficient="1"
             axial_segments="6" axial_damping_per_length="20" end_prestress="1">
    <bit diameter="D_hole" condition="pinned"/>
    <section name="near_bit_collar" length="1" outer_diameter="OD_dc" inner_diameter="ID_dc" youngs_modulus="E"
             density="rho"/>
    <stabilizer name="near_bit"/>
    <section name="span2_collars" length="9" outer_diameter="OD_dc" inner_diameter="ID_dc" youngs_modulus="E"
             density="rho"/>
    <stabilizer name="string"/>
    <section name="span3_collars" length="L_bha - 10" outer_diameter="OD_dc" inner_diameter="ID_dc"
             youngs_modulus="E" density="rho"/>
    <top condition="pinned"/>
    <point name="s1" x="0.5"/>
    <point name="s2" x="5.5"/>
    <point name="s3" x="19"/>
  </component>
