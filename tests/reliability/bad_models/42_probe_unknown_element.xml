<model name="m">
  <element id="V" type="Se" value="1"/>
  <element id="L" type="I" inertance="1"/>
  <bond from="V" to="L"/>
  <probe name="p" element="L2" quantity="flow"/>
</model>
