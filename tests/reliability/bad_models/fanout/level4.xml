<model name="level4">
  <element id="M" type="I" inertance="1"/>
  <port name="p" element="M"/>
  <component id="a" type="model" file="level5.xml"/>
  <component id="b" type="model" file="level5.xml"/>
  <component id="c" type="model" file="level5.xml"/>
</model>
