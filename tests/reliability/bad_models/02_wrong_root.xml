<graph name="m">
  <element id="V" type="Se" value="1"/>
</graph>
