<!-- An unbalance's rotational spin port on the plain junction that carries a span point's lateral motion
     (it should go to the rotation: a TorsionalRod end or a 1-junction with the BHA's polar inertia). -->
<model name="spin_on_lateral">
  <component id="span" type="ModalBeamSpan" length="10" youngs_modulus="207e9" density="7850"
             outer_diameter="0.2032" inner_diameter="0.0714" modes="2">
    <point name="mid" x="5"/>
  </component>
  <component id="unb" type="MassImbalance" mass="50" eccentricity="0.01"/>
  <element id="lateral" type="1"/>
  <connect from="unb.port" to="span.mid"/>
  <connect from="span.mid" to="lateral"/>
  <connect from="lateral" to="unb.spin"/>
</model>
