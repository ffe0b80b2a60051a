<model name="m">
  <component id="span" type="ModalBeamSpan" length="10" youngs_modulus="2e11" density="7850"
             outer_diameter="0.2" modes="2.5">
    <point name="mid" x="5"/>
  </component>
</model>
