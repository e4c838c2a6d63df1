<?xml version="1.0"?>
<!--
  Control surfaces and thrust-vectoring nozzles of the F-18 HARV.
  Each effector is a JSBSim actuator: first-order lag, rate limit, position limits (Systems/limits.xml).
  Commands in radians, signs as the seed paper: stabilators and aileron trailing edge down positive;
  rudder trailing edge left positive; fcs/tv-pitch-cmd-rad positive deflects thrust along +z body
  (down: a nose-up moment, the paper's delta_pv, eq. 2); fcs/tv-yaw-cmd-rad positive deflects it along
  +y (right: a nose-left moment, delta_yv); fcs/tv-roll-cmd-rad is differential nozzle pitch, the left
  nozzle tv-pitch - tv-roll and the right tv-pitch + tv-roll (positive rolls right).
  Per nozzle, T_x = T cos(dp) cos(dy), T_y = T cos(dp) sin(dy), T_z = T sin(dp) (eq. 2): JSBSim's thruster
  pitch-angle-rad is -dp, its yaw-angle-rad is dy.
  The paper's normalised vector commands of eq. 15 (T_y = T delta_y, T_z = T delta_z, |delta| &lt;= 1)
  are the small-angle view of the same thing: delta_z = sin(dp), delta_y = cos(dp) sin(dy)
  (see aircraft.model.normalised_vector_to_angles).
  Faults: each actuator's JSBSim malfunctions (malfunction/fail_stuck, fail_hardover, fail_zero)
  act on the plant; fcs/effectiveness/<effector> (1 unless a loss-of-effectiveness fault lowers it)
  multiplies what a surface's position does in the aerodynamics (aero/harv/*-deg) and a nozzle's
  deflection angle. The two nozzles share one yaw actuator; each then passes its yaw through its own
  pass-through actuator (no lag, no rate limit: output = input exactly), so that one nozzle's yaw
  vane can fail alone.
  Pilot and trim inputs (JSBSim's own, -1..1) add to the commands, so JSBSim's trim can fly it:
  pitch (fcs/elevator-cmd-norm + fcs/pitch-trim-cmd-norm) moves both stabilators (24 deg per unit,
  positive nose down) and the pitch vector (25 deg per unit, nose down) together; fcs/aileron-cmd-norm
  adds 24 deg of aileron per unit, fcs/rudder-cmd-norm 30 deg of rudder.
-->
<system name="actuators">
  <property value="0">fcs/stab-left-cmd-rad</property>
  <property value="0">fcs/stab-right-cmd-rad</property>
  <property value="0">fcs/aileron-cmd-rad</property>
  <property value="0">fcs/rudder-cmd-rad</property>
  <property value="0">fcs/tv-pitch-cmd-rad</property>
  <property value="0">fcs/tv-yaw-cmd-rad</property>
  <property value="0">fcs/tv-roll-cmd-rad</property>
  <property value="1">fcs/effectiveness/stab-left</property>
  <property value="1">fcs/effectiveness/stab-right</property>
  <property value="1">fcs/effectiveness/aileron</property>
  <property value="1">fcs/effectiveness/rudder</property>
  <property value="1">fcs/effectiveness/tv-pitch-left</property>
  <property value="1">fcs/effectiveness/tv-pitch-right</property>
  <property value="1">fcs/effectiveness/tv-yaw</property>
  <property value="1">fcs/effectiveness/tv-yaw-left</property>
  <property value="1">fcs/effectiveness/tv-yaw-right</property>
  <channel name="pilot and trim inputs">
    <summer name="fcs/pitch-norm">
      <input>fcs/elevator-cmd-norm</input>
      <input>fcs/pitch-trim-cmd-norm</input>
      <clipto><min>-1</min><max>1</max></clipto>
    </summer>
    <pure_gain name="fcs/pitch-norm-stab-rad">
      <input>fcs/pitch-norm</input>
      <gain>0.418879020479</gain>
    </pure_gain>
    <pure_gain name="fcs/pitch-norm-tv-rad">
      <input>fcs/pitch-norm</input>
      <gain>-0.436332312999</gain>
    </pure_gain>
  </channel>
  <channel name="stabilators">
    <summer name="fcs/stab-left-demand-rad">
      <description>command within the position limits, so the actuator states never wind up past them</description>
      <input>fcs/stab-left-cmd-rad</input>
      <input>fcs/pitch-norm-stab-rad</input>
      <clipto>
        <min>fcs/limits/stab-min-rad</min>
        <max>fcs/limits/stab-max-rad</max>
      </clipto>
    </summer>
    <summer name="fcs/stab-right-demand-rad">
      <description>command within the position limits, so the actuator states never wind up past them</description>
      <input>fcs/stab-right-cmd-rad</input>
      <input>fcs/pitch-norm-stab-rad</input>
      <clipto>
        <min>fcs/limits/stab-min-rad</min>
        <max>fcs/limits/stab-max-rad</max>
      </clipto>
    </summer>
    <actuator name="fcs/stab-left-actuator">
      <input>fcs/stab-left-demand-rad</input>
      <lag>fcs/actuators/surface-bandwidth-rps</lag>
      <rate_limit>fcs/limits/stab-rate-rps</rate_limit>
      <clipto>
        <min>fcs/limits/stab-min-rad</min>
        <max>fcs/limits/stab-max-rad</max>
      </clipto>
      <output>fcs/stab-left-pos-rad</output>
    </actuator>
    <actuator name="fcs/stab-right-actuator">
      <input>fcs/stab-right-demand-rad</input>
      <lag>fcs/actuators/surface-bandwidth-rps</lag>
      <rate_limit>fcs/limits/stab-rate-rps</rate_limit>
      <clipto>
        <min>fcs/limits/stab-min-rad</min>
        <max>fcs/limits/stab-max-rad</max>
      </clipto>
      <output>fcs/stab-right-pos-rad</output>
    </actuator>
    <fcs_function name="fcs/elevator-pos-rad">
      <description>symmetric stabilator (de = (dsl + dsr)/2, eq. 16), rad</description>
      <function><product><value>0.5</value><sum><property>fcs/stab-left-pos-rad</property><property>fcs/stab-right-pos-rad</property></sum></product></function>
    </fcs_function>
    <fcs_function name="fcs/stab-diff-pos-rad">
      <description>differential stabilator (da = (dsl - dsr)/2, eq. 16), rad</description>
      <function><product><value>0.5</value><difference><property>fcs/stab-left-pos-rad</property><property>fcs/stab-right-pos-rad</property></difference></product></function>
    </fcs_function>
  </channel>
  <channel name="aileron and rudder">
    <fcs_function name="fcs/aileron-demand-rad">
      <description>aileron command plus pilot input, rad</description>
      <function><sum><property>fcs/aileron-cmd-rad</property><product><property>fcs/aileron-cmd-norm</property><value>0.418879020479</value></product></sum></function>
      <clipto>
        <min>fcs/limits/aileron-min-rad</min>
        <max>fcs/limits/aileron-max-rad</max>
      </clipto>
    </fcs_function>
    <actuator name="fcs/aileron-actuator">
      <input>fcs/aileron-demand-rad</input>
      <lag>fcs/actuators/surface-bandwidth-rps</lag>
      <rate_limit>fcs/limits/aileron-rate-rps</rate_limit>
      <clipto>
        <min>fcs/limits/aileron-min-rad</min>
        <max>fcs/limits/aileron-max-rad</max>
      </clipto>
      <output>fcs/aileron-pos-rad</output>
    </actuator>
    <fcs_function name="fcs/rudder-demand-rad">
      <description>rudder command plus pilot input, rad</description>
      <function><sum><property>fcs/rudder-cmd-rad</property><product><property>fcs/rudder-cmd-norm</property><value>0.523598775598</value></product></sum></function>
      <clipto>
        <min>fcs/limits/rudder-min-rad</min>
        <max>fcs/limits/rudder-max-rad</max>
      </clipto>
    </fcs_function>
    <actuator name="fcs/rudder-actuator">
      <input>fcs/rudder-demand-rad</input>
      <lag>fcs/actuators/surface-bandwidth-rps</lag>
      <rate_limit>fcs/limits/rudder-rate-rps</rate_limit>
      <clipto>
        <min>fcs/limits/rudder-min-rad</min>
        <max>fcs/limits/rudder-max-rad</max>
      </clipto>
      <output>fcs/rudder-pos-rad</output>
    </actuator>
  </channel>
  <channel name="thrust-vectoring nozzles">
    <fcs_function name="fcs/tv-pitch-left-demand-rad">
      <description>left nozzle pitch: symmetric minus roll vector plus trim, rad</description>
      <function><sum><property>fcs/tv-pitch-cmd-rad</property><product><value>-1</value><property>fcs/tv-roll-cmd-rad</property></product><property>fcs/pitch-norm-tv-rad</property></sum></function>
      <clipto>
        <min>fcs/limits/tv-pitch-min-rad</min>
        <max>fcs/limits/tv-pitch-max-rad</max>
      </clipto>
    </fcs_function>
    <fcs_function name="fcs/tv-pitch-right-demand-rad">
      <description>right nozzle pitch: symmetric plus roll vector plus trim, rad</description>
      <function><sum><property>fcs/tv-pitch-cmd-rad</property><property>fcs/tv-roll-cmd-rad</property><property>fcs/pitch-norm-tv-rad</property></sum></function>
      <clipto>
        <min>fcs/limits/tv-pitch-min-rad</min>
        <max>fcs/limits/tv-pitch-max-rad</max>
      </clipto>
    </fcs_function>
    <actuator name="fcs/tv-pitch-left-actuator">
      <input>fcs/tv-pitch-left-demand-rad</input>
      <lag>fcs/actuators/nozzle-bandwidth-rps</lag>
      <rate_limit>fcs/limits/tv-pitch-rate-rps</rate_limit>
      <clipto>
        <min>fcs/limits/tv-pitch-min-rad</min>
        <max>fcs/limits/tv-pitch-max-rad</max>
      </clipto>
      <output>fcs/tv-pitch-left-pos-rad</output>
    </actuator>
    <actuator name="fcs/tv-pitch-right-actuator">
      <input>fcs/tv-pitch-right-demand-rad</input>
      <lag>fcs/actuators/nozzle-bandwidth-rps</lag>
      <rate_limit>fcs/limits/tv-pitch-rate-rps</rate_limit>
      <clipto>
        <min>fcs/limits/tv-pitch-min-rad</min>
        <max>fcs/limits/tv-pitch-max-rad</max>
      </clipto>
      <output>fcs/tv-pitch-right-pos-rad</output>
    </actuator>
    <summer name="fcs/tv-yaw-demand-rad">
      <description>command within the position limits, so the actuator states never wind up past them</description>
      <input>fcs/tv-yaw-cmd-rad</input>
      <clipto>
        <min>fcs/limits/tv-yaw-min-rad</min>
        <max>fcs/limits/tv-yaw-max-rad</max>
      </clipto>
    </summer>
    <actuator name="fcs/tv-yaw-actuator">
      <input>fcs/tv-yaw-demand-rad</input>
      <lag>fcs/actuators/nozzle-bandwidth-rps</lag>
      <rate_limit>fcs/limits/tv-yaw-rate-rps</rate_limit>
      <clipto>
        <min>fcs/limits/tv-yaw-min-rad</min>
        <max>fcs/limits/tv-yaw-max-rad</max>
      </clipto>
      <output>fcs/tv-yaw-pos-rad</output>
    </actuator>
    <fcs_function name="fcs/tv-pitch-pos-rad">
      <description>mean nozzle pitch (paper's delta_pv), rad</description>
      <function><product><value>0.5</value><sum><property>fcs/tv-pitch-left-pos-rad</property><property>fcs/tv-pitch-right-pos-rad</property></sum></product></function>
    </fcs_function>
    <fcs_function name="fcs/tv-roll-pos-rad">
      <description>differential nozzle pitch (roll vector), rad</description>
      <function><product><value>0.5</value><difference><property>fcs/tv-pitch-right-pos-rad</property><property>fcs/tv-pitch-left-pos-rad</property></difference></product></function>
    </fcs_function>
    <actuator name="fcs/tv-yaw-left-actuator">
      <description>left nozzle's yaw vane: passes the shared yaw on (a fault can stop it alone)</description>
      <input>fcs/tv-yaw-pos-rad</input>
      <clipto>
        <min>fcs/limits/tv-yaw-min-rad</min>
        <max>fcs/limits/tv-yaw-max-rad</max>
      </clipto>
      <output>fcs/tv-yaw-left-pos-rad</output>
    </actuator>
    <actuator name="fcs/tv-yaw-right-actuator">
      <description>right nozzle's yaw vane: passes the shared yaw on (a fault can stop it alone)</description>
      <input>fcs/tv-yaw-pos-rad</input>
      <clipto>
        <min>fcs/limits/tv-yaw-min-rad</min>
        <max>fcs/limits/tv-yaw-max-rad</max>
      </clipto>
      <output>fcs/tv-yaw-right-pos-rad</output>
    </actuator>
    <fcs_function name="fcs/nozzle-left-pitch-angle">
      <description>JSBSim thruster pitch angle is minus the paper's delta_pv, times the nozzle's pitch effectiveness</description>
      <function><product><value>-1</value><property>fcs/tv-pitch-left-pos-rad</property><property>fcs/effectiveness/tv-pitch-left</property></product></function>
      <output>propulsion/engine[0]/pitch-angle-rad</output>
    </fcs_function>
    <fcs_function name="fcs/nozzle-left-yaw-angle">
      <description>the nozzle's yaw vane angle times the yaw effectiveness (shared and its own)</description>
      <function><product><property>fcs/tv-yaw-left-pos-rad</property><property>fcs/effectiveness/tv-yaw</property><property>fcs/effectiveness/tv-yaw-left</property></product></function>
      <output>propulsion/engine[0]/yaw-angle-rad</output>
    </fcs_function>
    <fcs_function name="fcs/nozzle-right-pitch-angle">
      <description>JSBSim thruster pitch angle is minus the paper's delta_pv, times the nozzle's pitch effectiveness</description>
      <function><product><value>-1</value><property>fcs/tv-pitch-right-pos-rad</property><property>fcs/effectiveness/tv-pitch-right</property></product></function>
      <output>propulsion/engine[1]/pitch-angle-rad</output>
    </fcs_function>
    <fcs_function name="fcs/nozzle-right-yaw-angle">
      <description>the nozzle's yaw vane angle times the yaw effectiveness (shared and its own)</description>
      <function><product><property>fcs/tv-yaw-right-pos-rad</property><property>fcs/effectiveness/tv-yaw</property><property>fcs/effectiveness/tv-yaw-right</property></product></function>
      <output>propulsion/engine[1]/yaw-angle-rad</output>
    </fcs_function>
  </channel>
</system>
