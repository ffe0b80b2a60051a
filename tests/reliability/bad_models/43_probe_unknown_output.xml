<model name="m">
  <component id="hook" type="HoistingSpring" stiffness="1e6" damping="1e3" mass="100"/>
  <probe name="p" component="hook" output="torque"/>
</model>
