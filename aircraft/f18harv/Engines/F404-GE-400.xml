<?xml version="1.0"?>
<!--
  General Electric F404-GE-400 afterburning turbofan, one per side of the F-18 HARV.

  Data (shared/data/README.md, f404_max_ab_thrust_lbf.csv beside this file):
  * maximum-afterburner thrust versus altitude and Mach, from GE's simple real-time F404 model
    (S. A. Johnson, "A simple dynamic engine model for use in real-time aircraft simulation with
    thrust vectoring", NASA TM-4240, 1990). AugThrust below is that table divided by maxthrust.
  * military (dry) thrust: no table is published here, so MilThrust is the same table scaled by
    milthrust/maxthrust = 10700/16000 (the sea-level-static ratio of the F404-GE-400), as the data
    README suggests. IdleThrust is zero: no idle data is given, and dry thrust is then exactly
    milthrust * MilThrust * N2norm^2 (JSBSim's turbine law).
  * spool dynamics: first-order lags of 0.625 s (dry) and 0.55 s (afterburner) on the throttle,
    in Systems/propulsion.xml; the spool rates here are fast so that those lags dominate.
  Throttle: fcs/throttle-pos-norm runs 0..2 (augmethod 2): 0..1 dry, 1..2 afterburner; the FCS maps
  the pilot's 0..1 command onto it (0.5 = military, 1 = maximum afterburner).
  tsfc/atsfc: typical F404 values (0.81 and 1.74 lbm/h/lbf): fuel burns (about 15 lb/s for both
  engines in maximum afterburner, 0.7 % of the mass over a 16 s Herbst), from a tank at the CG,
  so the CG and the inertia stay put; set propulsion/fuel_freeze to hold the mass constant.
  propulsion/thrust-factor[#] (this engine's, Systems/propulsion.xml; 1 unless a thrust-loss fault
  lowers it) multiplies the dry and afterburner thrust.
-->
<turbine_engine name="F404-GE-400">
  <milthrust unit="LBS">   10700.0 </milthrust>
  <maxthrust unit="LBS">   16000.0 </maxthrust>
  <bypassratio>     0.34 </bypassratio>
  <tsfc>            0.81 </tsfc>
  <atsfc>           1.74 </atsfc>
  <idlen1>         30.0 </idlen1>
  <idlen2>         60.0 </idlen2>
  <maxn1>         100.0 </maxn1>
  <maxn2>         100.0 </maxn2>
  <n1spinup>     1000.0 </n1spinup>
  <n2spinup>     1000.0 </n2spinup>
  <n1spindown>    0.001 </n1spindown>
  <n2spindown>    0.001 </n2spindown>
  <augmented>         1 </augmented>
  <augmethod>         2 </augmethod>
  <injected>          0 </injected>

  <function name="IdleThrust">
   <description>idle thrust / milthrust: zero (no data)</description>
   <table>
    <independentVar lookup="row">velocities/mach</independentVar>
    <independentVar lookup="column">atmosphere/density-altitude</independentVar>
    <tableData>
                  0    10000    20000    30000    35000    40000    50000
      0.0   0.00000  0.00000  0.00000  0.00000  0.00000  0.00000  0.00000
      0.1   0.00000  0.00000  0.00000  0.00000  0.00000  0.00000  0.00000
      0.2   0.00000  0.00000  0.00000  0.00000  0.00000  0.00000  0.00000
      0.3   0.00000  0.00000  0.00000  0.00000  0.00000  0.00000  0.00000
      0.4   0.00000  0.00000  0.00000  0.00000  0.00000  0.00000  0.00000
      0.5   0.00000  0.00000  0.00000  0.00000  0.00000  0.00000  0.00000
      0.6   0.00000  0.00000  0.00000  0.00000  0.00000  0.00000  0.00000
      0.7   0.00000  0.00000  0.00000  0.00000  0.00000  0.00000  0.00000
      0.8   0.00000  0.00000  0.00000  0.00000  0.00000  0.00000  0.00000
      0.9   0.00000  0.00000  0.00000  0.00000  0.00000  0.00000  0.00000
    </tableData>
   </table>
  </function>

  <function name="MilThrust">
   <description>military thrust / milthrust: the afterburner table scaled (see header)</description>
   <product>
    <property>propulsion/thrust-factor[#]</property>
   <table>
    <independentVar lookup="row">velocities/mach</independentVar>
    <independentVar lookup="column">atmosphere/density-altitude</independentVar>
    <tableData>
                  0    10000    20000    30000    35000    40000    50000
      0.0   1.00000  0.76000  0.53625  0.33813  0.25656  0.19737  0.11481
      0.1   1.00000  0.76406  0.54150  0.34156  0.25894  0.20156  0.11644
      0.2   1.01562  0.78500  0.54844  0.35087  0.26737  0.20394  0.11919
      0.3   1.07375  0.83188  0.58325  0.37525  0.28581  0.22169  0.13137
      0.4   1.13938  0.88375  0.61706  0.40381  0.30794  0.23819  0.14613
      0.5   1.20188  0.93937  0.66125  0.44300  0.33613  0.25800  0.15806
      0.6   1.27062  0.98500  0.71375  0.48375  0.36812  0.28413  0.17150
      0.7   1.37125  1.06438  0.77687  0.52963  0.41713  0.31919  0.19000
      0.8   1.45562  1.14813  0.84437  0.58050  0.46950  0.35719  0.21219
      0.9   1.48812  1.24313  0.91938  0.63875  0.51319  0.40281  0.23513
    </tableData>
   </table>
   </product>
  </function>

  <function name="AugThrust">
   <description>maximum-afterburner thrust / maxthrust (GE real-time F404 model)</description>
   <product>
    <property>propulsion/thrust-factor[#]</property>
   <table>
    <independentVar lookup="row">velocities/mach</independentVar>
    <independentVar lookup="column">atmosphere/density-altitude</independentVar>
    <tableData>
                  0    10000    20000    30000    35000    40000    50000
      0.0   1.00000  0.76000  0.53625  0.33813  0.25656  0.19737  0.11481
      0.1   1.00000  0.76406  0.54150  0.34156  0.25894  0.20156  0.11644
      0.2   1.01562  0.78500  0.54844  0.35087  0.26737  0.20394  0.11919
      0.3   1.07375  0.83188  0.58325  0.37525  0.28581  0.22169  0.13137
      0.4   1.13938  0.88375  0.61706  0.40381  0.30794  0.23819  0.14613
      0.5   1.20188  0.93937  0.66125  0.44300  0.33613  0.25800  0.15806
      0.6   1.27062  0.98500  0.71375  0.48375  0.36812  0.28413  0.17150
      0.7   1.37125  1.06438  0.77687  0.52963  0.41713  0.31919  0.19000
      0.8   1.45562  1.14813  0.84437  0.58050  0.46950  0.35719  0.21219
      0.9   1.48812  1.24313  0.91938  0.63875  0.51319  0.40281  0.23513
    </tableData>
   </table>
   </product>
  </function>
</turbine_engine>
