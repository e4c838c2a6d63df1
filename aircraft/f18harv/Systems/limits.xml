<?xml version="1.0"?>
<!--
  Effector limits of the F-18 HARV: position limits per named set, rate limits (the same in
  every set: shared/data harv_mass_geometry.toml [limits.aircraft]; 80 deg/s for the thrust vector,
  eq. 4 of the paper) and actuator bandwidths.
  fcs/limit-set selects the position limits at run time: 0 paper (default), 1 aircraft,
  2 paper-free-aileron. The selected limits, in radians, are fcs/limits/<effector>-min-rad,
  -max-rad and -rate-rps, effector one of stab (each half), aileron, rudder, tv-pitch (each
  nozzle), tv-yaw. Sets in degrees: fcs/limits/<set>/<effector>-min-deg and -max-deg.
-->
<system name="limits">
  <!-- set 0, paper: the seed paper's limits: eq. 26 (aileron +-24, rudder +-30, elevator -24..+10, applied to each stabilator half) and eq. 3 (pitch vector -25..+16, yaw vector -20..+11) -->
  <property value="-24">fcs/limits/paper/stab-min-deg</property>
  <property value="10">fcs/limits/paper/stab-max-deg</property>
  <property value="-24">fcs/limits/paper/aileron-min-deg</property>
  <property value="24">fcs/limits/paper/aileron-max-deg</property>
  <property value="-30">fcs/limits/paper/rudder-min-deg</property>
  <property value="30">fcs/limits/paper/rudder-max-deg</property>
  <property value="-25">fcs/limits/paper/tv-pitch-min-deg</property>
  <property value="16">fcs/limits/paper/tv-pitch-max-deg</property>
  <property value="-20">fcs/limits/paper/tv-yaw-min-deg</property>
  <property value="11">fcs/limits/paper/tv-yaw-max-deg</property>
  <!-- set 1, aircraft: the real aircraft: TM-110216 tables 6.1/6.2 and TP-97-206539 table 1 (stabilator -24..+10.5, aileron -25..+42, rudder +-30); thrust vector +-12.5, the vanes' effective deflection -->
  <property value="-24">fcs/limits/aircraft/stab-min-deg</property>
  <property value="10.5">fcs/limits/aircraft/stab-max-deg</property>
  <property value="-25">fcs/limits/aircraft/aileron-min-deg</property>
  <property value="42">fcs/limits/aircraft/aileron-max-deg</property>
  <property value="-30">fcs/limits/aircraft/rudder-min-deg</property>
  <property value="30">fcs/limits/aircraft/rudder-max-deg</property>
  <property value="-12.5">fcs/limits/aircraft/tv-pitch-min-deg</property>
  <property value="12.5">fcs/limits/aircraft/tv-pitch-max-deg</property>
  <property value="-12.5">fcs/limits/aircraft/tv-yaw-min-deg</property>
  <property value="12.5">fcs/limits/aircraft/tv-yaw-max-deg</property>
  <!-- set 2, paper-free-aileron: the paper's limits with the aileron unconstrained (+-90 deg), its 'unconstrained aileron' case -->
  <property value="-24">fcs/limits/paper-free-aileron/stab-min-deg</property>
  <property value="10">fcs/limits/paper-free-aileron/stab-max-deg</property>
  <property value="-90">fcs/limits/paper-free-aileron/aileron-min-deg</property>
  <property value="90">fcs/limits/paper-free-aileron/aileron-max-deg</property>
  <property value="-30">fcs/limits/paper-free-aileron/rudder-min-deg</property>
  <property value="30">fcs/limits/paper-free-aileron/rudder-max-deg</property>
  <property value="-25">fcs/limits/paper-free-aileron/tv-pitch-min-deg</property>
  <property value="16">fcs/limits/paper-free-aileron/tv-pitch-max-deg</property>
  <property value="-20">fcs/limits/paper-free-aileron/tv-yaw-min-deg</property>
  <property value="11">fcs/limits/paper-free-aileron/tv-yaw-max-deg</property>
  <!-- which set is in force: 0 paper, 1 aircraft, 2 paper-free-aileron -->
  <property value="0">fcs/limit-set</property>
  <!-- rate limits, deg/s -->
  <property value="40">fcs/limits/stab-rate-dps</property>
  <property value="100">fcs/limits/aileron-rate-dps</property>
  <property value="82">fcs/limits/rudder-rate-dps</property>
  <property value="80">fcs/limits/tv-pitch-rate-dps</property>
  <property value="80">fcs/limits/tv-yaw-rate-dps</property>
  <!-- first-order actuator lags, 1/s: assumed (no data given), typical of F/A-18 surface servos; nozzle vanes a little slower -->
  <property value="40">fcs/actuators/surface-bandwidth-rps</property>
  <property value="30">fcs/actuators/nozzle-bandwidth-rps</property>
  <channel name="limit selection">
    <switch name="fcs/limits/stab-min-deg">
      <default value="fcs/limits/paper/stab-min-deg"/>
      <test value="fcs/limits/aircraft/stab-min-deg"> fcs/limit-set == 1 </test>
      <test value="fcs/limits/paper-free-aileron/stab-min-deg"> fcs/limit-set == 2 </test>
    </switch>
    <pure_gain name="fcs/limits/stab-min-rad">
      <input>fcs/limits/stab-min-deg</input>
      <gain>0.0174532925199</gain>
    </pure_gain>
    <switch name="fcs/limits/stab-max-deg">
      <default value="fcs/limits/paper/stab-max-deg"/>
      <test value="fcs/limits/aircraft/stab-max-deg"> fcs/limit-set == 1 </test>
      <test value="fcs/limits/paper-free-aileron/stab-max-deg"> fcs/limit-set == 2 </test>
    </switch>
    <pure_gain name="fcs/limits/stab-max-rad">
      <input>fcs/limits/stab-max-deg</input>
      <gain>0.0174532925199</gain>
    </pure_gain>
    <pure_gain name="fcs/limits/stab-rate-rps">
      <input>fcs/limits/stab-rate-dps</input>
      <gain>0.0174532925199</gain>
    </pure_gain>
    <switch name="fcs/limits/aileron-min-deg">
      <default value="fcs/limits/paper/aileron-min-deg"/>
      <test value="fcs/limits/aircraft/aileron-min-deg"> fcs/limit-set == 1 </test>
      <test value="fcs/limits/paper-free-aileron/aileron-min-deg"> fcs/limit-set == 2 </test>
    </switch>
    <pure_gain name="fcs/limits/aileron-min-rad">
      <input>fcs/limits/aileron-min-deg</input>
      <gain>0.0174532925199</gain>
    </pure_gain>
    <switch name="fcs/limits/aileron-max-deg">
      <default value="fcs/limits/paper/aileron-max-deg"/>
      <test value="fcs/limits/aircraft/aileron-max-deg"> fcs/limit-set == 1 </test>
      <test value="fcs/limits/paper-free-aileron/aileron-max-deg"> fcs/limit-set == 2 </test>
    </switch>
    <pure_gain name="fcs/limits/aileron-max-rad">
      <input>fcs/limits/aileron-max-deg</input>
      <gain>0.0174532925199</gain>
    </pure_gain>
    <pure_gain name="fcs/limits/aileron-rate-rps">
      <input>fcs/limits/aileron-rate-dps</input>
      <gain>0.0174532925199</gain>
    </pure_gain>
    <switch name="fcs/limits/rudder-min-deg">
      <default value="fcs/limits/paper/rudder-min-deg"/>
      <test value="fcs/limits/aircraft/rudder-min-deg"> fcs/limit-set == 1 </test>
      <test value="fcs/limits/paper-free-aileron/rudder-min-deg"> fcs/limit-set == 2 </test>
    </switch>
    <pure_gain name="fcs/limits/rudder-min-rad">
      <input>fcs/limits/rudder-min-deg</input>
      <gain>0.0174532925199</gain>
    </pure_gain>
    <switch name="fcs/limits/rudder-max-deg">
      <default value="fcs/limits/paper/rudder-max-deg"/>
      <test value="fcs/limits/aircraft/rudder-max-deg"> fcs/limit-set == 1 </test>
      <test value="fcs/limits/paper-free-aileron/rudder-max-deg"> fcs/limit-set == 2 </test>
    </switch>
    <pure_gain name="fcs/limits/rudder-max-rad">
      <input>fcs/limits/rudder-max-deg</input>
      <gain>0.0174532925199</gain>
    </pure_gain>
    <pure_gain name="fcs/limits/rudder-rate-rps">
      <input>fcs/limits/rudder-rate-dps</input>
      <gain>0.0174532925199</gain>
    </pure_gain>
    <switch name="fcs/limits/tv-pitch-min-deg">
      <default value="fcs/limits/paper/tv-pitch-min-deg"/>
      <test value="fcs/limits/aircraft/tv-pitch-min-deg"> fcs/limit-set == 1 </test>
      <test value="fcs/limits/paper-free-aileron/tv-pitch-min-deg"> fcs/limit-set == 2 </test>
    </switch>
    <pure_gain name="fcs/limits/tv-pitch-min-rad">
      <input>fcs/limits/tv-pitch-min-deg</input>
      <gain>0.0174532925199</gain>
    </pure_gain>
    <switch name="fcs/limits/tv-pitch-max-deg">
      <default value="fcs/limits/paper/tv-pitch-max-deg"/>
      <test value="fcs/limits/aircraft/tv-pitch-max-deg"> fcs/limit-set == 1 </test>
      <test value="fcs/limits/paper-free-aileron/tv-pitch-max-deg"> fcs/limit-set == 2 </test>
    </switch>
    <pure_gain name="fcs/limits/tv-pitch-max-rad">
      <input>fcs/limits/tv-pitch-max-deg</input>
      <gain>0.0174532925199</gain>
    </pure_gain>
    <pure_gain name="fcs/limits/tv-pitch-rate-rps">
      <input>fcs/limits/tv-pitch-rate-dps</input>
      <gain>0.0174532925199</gain>
    </pure_gain>
    <switch name="fcs/limits/tv-yaw-min-deg">
      <default value="fcs/limits/paper/tv-yaw-min-deg"/>
      <test value="fcs/limits/aircraft/tv-yaw-min-deg"> fcs/limit-set == 1 </test>
      <test value="fcs/limits/paper-free-aileron/tv-yaw-min-deg"> fcs/limit-set == 2 </test>
    </switch>
    <pure_gain name="fcs/limits/tv-yaw-min-rad">
      <input>fcs/limits/tv-yaw-min-deg</input>
      <gain>0.0174532925199</gain>
    </pure_gain>
    <switch name="fcs/limits/tv-yaw-max-deg">
      <default value="fcs/limits/paper/tv-yaw-max-deg"/>
      <test value="fcs/limits/aircraft/tv-yaw-max-deg"> fcs/limit-set == 1 </test>
      <test value="fcs/limits/paper-free-aileron/tv-yaw-max-deg"> fcs/limit-set == 2 </test>
    </switch>
    <pure_gain name="fcs/limits/tv-yaw-max-rad">
      <input>fcs/limits/tv-yaw-max-deg</input>
      <gain>0.0174532925199</gain>
    </pure_gain>
    <pure_gain name="fcs/limits/tv-yaw-rate-rps">
      <input>fcs/limits/tv-yaw-rate-dps</input>
      <gain>0.0174532925199</gain>
    </pure_gain>
  </channel>
</system>
