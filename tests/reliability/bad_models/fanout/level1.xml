<model name="level1">
  <element id="M" type="I" inertance="1"/>
  <port name="p" element="M"/>
  <component id="a" type="model" file="level2.xml"/>
  <component id="b" type="model" file="level2.xml"/>
  <component id="c" type="model" file="level2.xml"/>
</model>
