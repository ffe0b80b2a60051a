<!-- Each level includes the next three times, twelve levels deep: 3 + 9 + ... + 3^11 = 265719
     include instances of twelve tiny files (within the depth limit of 16). Before the limit on the
     total included work this took minutes and gigabytes. -->
<model name="fanout">
  <component id="a" type="model" file="fanout/level1.xml"/>
  <component id="b" type="model" file="fanout/level1.xml"/>
  <component id="c" type="model" file="fanout/level1.xml"/>
</model>
