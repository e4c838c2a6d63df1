<?xml version="1.0"?>
<?xml-stylesheet type="text/xsl" href="http://jsbsim.sourceforge.net/JSBSim.xsl"?>
<fdm_config name="f18harv" version="2.0" release="BETA"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:noNamespaceSchemaLocation="http://jsbsim.sourceforge.net/JSBSim.xsd">

  <fileheader>
    <author>harv project</author>
    <filecreationdate>2026-12-14</filecreationdate>
    <version>0.1</version>
    <description>NASA F-18 High Alpha Research Vehicle (phases 2/3) with pitch and yaw thrust vectoring</description>
    <reference refID="TM-107601" author="NASA Dryden" title="F-18 HARV aerodynamic database (f18bas)" date="1994"/>
    <reference refID="TM-4240" author="S. A. Johnson" title="A simple dynamic engine model for use in a real-time aircraft simulation with thrust vectoring" date="1990"/>
    <reference refID="TM-110216" author="NASA" title="HARV control-law design: surface and vane limits" date="1996"/>
    <reference refID="TP-97-206539" author="NASA" title="F-18 HARV mass properties and surface limits" date="1997"/>
    <reference refID="herbst-DI" author="(seed paper)" title="Design of a tracking control system for an optimal post-stall manoeuvre using dynamic inversion" date=""/>
    <note>
      Numbers come from shared/data (harv_mass_geometry.toml, harv_aero_alpha.csv,
      f404_max_ab_thrust_lbf.csv). Structural frame: x aft (fuselage station), y right (butt
      line), z up (water line), inches. The aerodynamics are in a separate, swappable file
      (aero/harv_tables.xml, written by `harv aero build`); aero/harv_polynomial.xml is a
      polynomial-in-alpha fit of the same tables.
      Control properties (all radians): fcs/stab-left-cmd-rad, fcs/stab-right-cmd-rad,
      fcs/aileron-cmd-rad, fcs/rudder-cmd-rad, fcs/tv-pitch-cmd-rad, fcs/tv-yaw-cmd-rad,
      fcs/tv-roll-cmd-rad; the pilot/trim inputs fcs/elevator-cmd-norm, fcs/pitch-trim-cmd-norm,
      fcs/aileron-cmd-norm, fcs/rudder-cmd-norm are added to them. fcs/limit-set selects the
      effector limits: 0 paper (default), 1 aircraft, 2 paper with the aileron unconstrained.
    </note>
  </fileheader>

  <metrics>
    <wingarea unit="FT2"> 400.0 </wingarea>
    <wingspan unit="FT"> 37.42 </wingspan>
    <chord unit="FT"> 11.52 </chord>
    <wing_incidence unit="DEG"> 0.0 </wing_incidence>
    <!-- Moment reference point: 0.255 cbar, 0.017 cbar (2.350 in) aft of the CG at 0.238 cbar,
         0.449 ft (5.388 in) above it. -->
    <location name="AERORP" unit="IN">
      <x> 459.230 </x>
      <y> 0.0 </y>
      <z> 110.738 </z>
    </location>
    <location name="EYEPOINT" unit="IN">
      <x> 200.0 </x>
      <y> 0.0 </y>
      <z> 140.0 </z>
    </location>
    <location name="VRP" unit="IN">
      <x> 456.88 </x>
      <y> 0.0 </y>
      <z> 105.35 </z>
    </location>
  </metrics>

  <!-- Test weight 36,099 lbf: 30,099 lbf empty plus 6,000 lbf of fuel in one tank at the CG, so
       burning fuel moves neither the CG nor the inertia. Inertia of the whole aircraft at the test
       weight; Ixz is the product of inertia (integral of x z dm, body axes), entered with
       negated_crossproduct_inertia="false" so that the value is the textbook one of eq. 21-22. -->
  <mass_balance negated_crossproduct_inertia="false">
    <ixx unit="SLUG*FT2"> 22789.0 </ixx>
    <iyy unit="SLUG*FT2"> 176809.0 </iyy>
    <izz unit="SLUG*FT2"> 191744.0 </izz>
    <ixy unit="SLUG*FT2"> 0.0 </ixy>
    <ixz unit="SLUG*FT2"> -2305.0 </ixz>
    <iyz unit="SLUG*FT2"> 0.0 </iyz>
    <emptywt unit="LBS"> 30099.0 </emptywt>
    <location name="CG" unit="IN">
      <x> 456.88 </x>
      <y> 0.0 </y>
      <z> 105.35 </z>
    </location>
  </mass_balance>

  <!-- No landing gear: the model is for flight, and the harness ends a flight that reaches the
       ground. (Tyres would also push a flight that starts at sea level, as the paper's does.) -->
  <ground_reactions/>

  <!-- Two F404-GE-400 engines, each with its own nozzle: 16.4 ft (196.8 in) aft of the CG,
       0.55 ft (6.6 in) above it, 1.775 ft (21.3 in) either side of the centre line. The
       nozzles' pitch-angle-rad and yaw-angle-rad are driven by Systems/actuators.xml. -->
  <propulsion>
    <engine file="F404-GE-400">
      <feed> 0 </feed>
      <thruster file="direct">
        <location unit="IN"><x> 653.68 </x><y> -21.3 </y><z> 111.95 </z></location>
        <orient unit="DEG"><roll> 0.0 </roll><pitch> 0.0 </pitch><yaw> 0.0 </yaw></orient>
      </thruster>
    </engine>
    <engine file="F404-GE-400">
      <feed> 0 </feed>
      <thruster file="direct">
        <location unit="IN"><x> 653.68 </x><y> 21.3 </y><z> 111.95 </z></location>
        <orient unit="DEG"><roll> 0.0 </roll><pitch> 0.0 </pitch><yaw> 0.0 </yaw></orient>
      </thruster>
    </engine>
    <tank type="FUEL">
      <location unit="IN"><x> 456.88 </x><y> 0.0 </y><z> 105.35 </z></location>
      <capacity unit="LBS"> 10860.0 </capacity>
      <contents unit="LBS"> 6000.0 </contents>
    </tank>
  </propulsion>

  <system file="limits"/>
  <system file="actuators"/>
  <system file="propulsion"/>

  <aerodynamics file="aero/harv_tables"/>

</fdm_config>
