<model name="level12">
  <element id="M" type="I" inertance="1"/>
  <port name="p" element="M"/>
</model>
