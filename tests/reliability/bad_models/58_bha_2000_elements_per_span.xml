<!-- Three spans of 2000 elements each (the parameter's maximum): 12002 DOF, dense FE matrices of
     1.15 GB each and hours of eigen-solution; it ended in std::bad_alloc or ran for hours. -->
<model name="m">
  <component id="bha" type="MultiSpanBha" section1_length="28" section1_outer_diameter="0.2032"
             section1_inner_diameter="0.0714" youngs_modulus="210e9" density="7850"
             stabilizer1_position="1" stabilizer2_position="10" elements_per_span="2000" modes="4">
    <point name="s1" x="0.5"/>
  </component>
</model>
