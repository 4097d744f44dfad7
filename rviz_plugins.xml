<library path="lib/libyamabico_leg_rviz">
  <class name="yamabico_leg/LegPanel" type="yamabico_leg::LegPanel" base_class_type="rviz::Panel">
    <description>
      Drives one leg_node (doc/contract.md 7.6): its namespace, a text box for a command sequence
      sent with leg/execute (an error marked where it is), the replies in seq order, the leg
      status, and terminate, cancel, stop and emergency-stop buttons.
    </description>
  </class>
</library>
