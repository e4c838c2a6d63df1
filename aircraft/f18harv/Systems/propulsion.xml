<?xml version="1.0"?>
<!--
  Throttles of the two F404s. The pilot command fcs/throttle-cmd-norm[i] runs 0..1: 0..0.5 dry (0.5 =
  military), 0.5..1 afterburner (1 = maximum). It is split into a dry and an afterburner part, each
  through a first-order lag standing for the spool dynamics of GE's real-time F404 model (time constant
  0.625 s dry, 0.55 s in afterburner; shared/data/README.md), and recombined into JSBSim's 0..2 turbine
  throttle fcs/throttle-pos-norm[i] (augmethod 2: above 1 is afterburner).
  Faults: propulsion/thrust-factor[i] (1 unless a thrust-loss fault lowers it) multiplies the engine's
  dry and afterburner thrust (Engines/F404-GE-400.xml); a flame-out sets both spools'
  malfunction/fail_zero, so the thrust spools down through the lags above to idle (zero).
-->
<system name="propulsion">
  <property value="1">propulsion/thrust-factor[0]</property>
  <property value="1">propulsion/thrust-factor[1]</property>
  <property value="1.6">propulsion/spool-lag-dry-rps</property>
  <property value="1.81818181818">propulsion/spool-lag-ab-rps</property>
  <channel name="throttles">
    <fcs_function name="fcs/throttle-dry-demand[0]">
      <description>engine 0: dry part of the command, 0..1</description>
      <function><product><value>2</value><min><property>fcs/throttle-cmd-norm[0]</property><value>0.5</value></min></product></function>
    </fcs_function>
    <fcs_function name="fcs/throttle-ab-demand[0]">
      <description>engine 0: afterburner part of the command, 0..1</description>
      <function><product><value>2</value><max><difference><property>fcs/throttle-cmd-norm[0]</property><value>0.5</value></difference><value>0</value></max></product></function>
    </fcs_function>
    <actuator name="fcs/throttle-dry-spool[0]">
      <input>fcs/throttle-dry-demand[0]</input>
      <lag>propulsion/spool-lag-dry-rps</lag>
      <clipto><min>0</min><max>1</max></clipto>
    </actuator>
    <actuator name="fcs/throttle-ab-spool[0]">
      <input>fcs/throttle-ab-demand[0]</input>
      <lag>propulsion/spool-lag-ab-rps</lag>
      <clipto><min>0</min><max>1</max></clipto>
    </actuator>
    <summer name="fcs/throttle-turbine[0]">
      <input>fcs/throttle-dry-spool[0]</input>
      <input>fcs/throttle-ab-spool[0]</input>
      <output>fcs/throttle-pos-norm[0]</output>
    </summer>
    <fcs_function name="fcs/throttle-dry-demand[1]">
      <description>engine 1: dry part of the command, 0..1</description>
      <function><product><value>2</value><min><property>fcs/throttle-cmd-norm[1]</property><value>0.5</value></min></product></function>
    </fcs_function>
    <fcs_function name="fcs/throttle-ab-demand[1]">
      <description>engine 1: afterburner part of the command, 0..1</description>
      <function><product><value>2</value><max><difference><property>fcs/throttle-cmd-norm[1]</property><value>0.5</value></difference><value>0</value></max></product></function>
    </fcs_function>
    <actuator name="fcs/throttle-dry-spool[1]">
      <input>fcs/throttle-dry-demand[1]</input>
      <lag>propulsion/spool-lag-dry-rps</lag>
      <clipto><min>0</min><max>1</max></clipto>
    </actuator>
    <actuator name="fcs/throttle-ab-spool[1]">
      <input>fcs/throttle-ab-demand[1]</input>
      <lag>propulsion/spool-lag-ab-rps</lag>
      <clipto><min>0</min><max>1</max></clipto>
    </actuator>
    <summer name="fcs/throttle-turbine[1]">
      <input>fcs/throttle-dry-spool[1]</input>
      <input>fcs/throttle-ab-spool[1]</input>
      <output>fcs/throttle-pos-norm[1]</output>
    </summer>
  </channel>
</system>
