<?xml version="1.0"?>
<!--
  F-18 HARV aerodynamics for JSBSim, written by `harv aero build`: do not edit by hand,
  rebuild from the table instead.
  Source table: harv_aero_alpha.csv (sha256 1f4113e56f9b31072916eb523d3e5e7890bec4ef4c949e17aa21991851d0160c)
  Data: NASA F-18 HARV aerodynamic database (TM-107601 'f18bas' lineage); see
  shared/data/README.md. Coefficients versus alpha only; beta effects linear.
  Form: polynomial (least-squares polynomials in alpha, rad)
  Forces in the wind frame; moments in body axes about AERORP.
  Fit error on the table (max abs, rms):
    CL       1.500e-01 6.758e-02
    CL_q     3.562e-02 1.325e-02
    CL_dsl   6.428e-04 2.947e-04
    CL_dsr   6.428e-04 2.947e-04
    CD0      8.822e-02 4.318e-02
    CD_q     1.220e-03 3.037e-04
    CD_dsl   8.762e-04 2.914e-04
    CD_dsr   8.762e-04 2.914e-04
    Cm       7.537e-02 3.227e-02
    Cm_q     1.135e-01 4.155e-02
    Cm_dsl   6.320e-04 2.699e-04
    Cm_dsr   6.320e-04 2.699e-04
    CY_beta  1.465e-03 6.963e-04
    CY_p     2.293e-03 7.125e-04
    CY_r     4.529e-03 1.690e-03
    CY_dsl   2.122e-04 9.172e-05
    CY_dsr   2.122e-04 9.172e-05
    CY_da    2.976e-04 1.226e-04
    CY_dr    3.320e-04 1.503e-04
    Cl_beta  8.792e-04 3.672e-04
    Cl_p     4.835e-03 1.465e-03
    Cl_r     8.219e-04 3.034e-04
    Cl_dsl   3.709e-05 1.869e-05
    Cl_dsr   3.709e-05 1.869e-05
    Cl_da    8.560e-05 3.420e-05
    Cl_dr    5.591e-05 2.662e-05
    Cn_beta  4.610e-04 1.714e-04
    Cn_p     1.086e-03 4.024e-04
    Cn_r     1.041e-03 4.458e-04
    Cn_dsl   2.113e-04 9.015e-05
    Cn_dsr   1.305e-04 5.320e-05
    Cn_da    9.652e-05 2.751e-05
    Cn_dr    8.225e-05 3.953e-05
-->
<aerodynamics>
  <!-- the alpha range JSBSim's trim searches (see aircraft.aerobuild.TRIM_ALPHA_MAX_DEG) -->
  <alphalimits unit="DEG"><min>-14</min><max>70</max></alphalimits>
  <function name="aero/harv/alpha-fit-rad">
    <description>alpha (rad) held within the fitted range, so the polynomials do not run away outside it</description>
    <max><value>-0.244346095</value><min><value>1.57079633</value><property>aero/alpha-rad</property></min></max>
  </function>
  <function name="aero/harv/p-hat-deg">
    <description>p b/2V in degrees</description>
    <product><property>velocities/p-aero-rad_sec</property><property>aero/bi2vel</property><value>57.2957795</value></product>
  </function>
  <function name="aero/harv/q-hat-deg">
    <description>q cbar/2V in degrees</description>
    <product><property>velocities/q-aero-rad_sec</property><property>aero/ci2vel</property><value>57.2957795</value></product>
  </function>
  <function name="aero/harv/r-hat-deg">
    <description>r b/2V in degrees</description>
    <product><property>velocities/r-aero-rad_sec</property><property>aero/bi2vel</property><value>57.2957795</value></product>
  </function>
  <function name="aero/harv/dsl-deg">
    <description>left stabilator position in degrees, times its effectiveness (fcs/effectiveness/*: 1 unless a loss-of-effectiveness fault lowers it)</description>
    <product><property>fcs/stab-left-pos-rad</property><property>fcs/effectiveness/stab-left</property><value>57.2957795</value></product>
  </function>
  <function name="aero/harv/dsr-deg">
    <description>right stabilator position in degrees, times its effectiveness (fcs/effectiveness/*: 1 unless a loss-of-effectiveness fault lowers it)</description>
    <product><property>fcs/stab-right-pos-rad</property><property>fcs/effectiveness/stab-right</property><value>57.2957795</value></product>
  </function>
  <function name="aero/harv/da-deg">
    <description>aileron position in degrees, times its effectiveness (fcs/effectiveness/*: 1 unless a loss-of-effectiveness fault lowers it)</description>
    <product><property>fcs/aileron-pos-rad</property><property>fcs/effectiveness/aileron</property><value>57.2957795</value></product>
  </function>
  <function name="aero/harv/dr-deg">
    <description>rudder position in degrees, times its effectiveness (fcs/effectiveness/*: 1 unless a loss-of-effectiveness fault lowers it)</description>
    <product><property>fcs/rudder-pos-rad</property><property>fcs/effectiveness/rudder</property><value>57.2957795</value></product>
  </function>
  <function name="aero/harv/CL">
    <description>CL: static part at zero rates and controls (no unit); polynomial of degree 4 in alpha (rad), max error 0.15 on the table</description>
    <sum>
      <value>0.0721569248</value>
      <product><value>4.92012851</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>-1.89618447</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>-3.34365772</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>1.64443231</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/CL_q">
    <description>CL_q: derivative of CL per degree of q cbar/2V (deg); polynomial of degree 6 in alpha (rad), max error 0.0356 on the table</description>
    <sum>
      <value>0.0753548527</value>
      <product><value>-0.184332</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>0.00546070041</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>2.39536269</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>-4.40303154</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>2.85549598</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>-0.633079772</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/CL_dsl">
    <description>CL_dsl: derivative of CL per degree of left stabilator (deg, trailing edge down); polynomial of degree 6 in alpha (rad), max error 0.000643 on the table</description>
    <sum>
      <value>0.00648540651</value>
      <product><value>0.00421546772</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>-0.00896471481</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>-0.000833649608</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>-0.00553468832</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>0.00872120987</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>-0.00266764985</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/CL_dsr">
    <description>CL_dsr: derivative of CL per degree of right stabilator (deg, trailing edge down); polynomial of degree 6 in alpha (rad), max error 0.000643 on the table</description>
    <sum>
      <value>0.00648540651</value>
      <product><value>0.00421546772</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>-0.00896471481</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>-0.000833649608</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>-0.00553468832</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>0.00872120987</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>-0.00266764985</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/CD0">
    <description>CD0: static part at zero rates and controls (no unit); polynomial of degree 4 in alpha (rad), max error 0.0882 on the table</description>
    <sum>
      <value>-0.0140870114</value>
      <product><value>0.152424872</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>4.98363366</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>-4.16340138</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>0.941829494</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/CD_q">
    <description>CD_q: derivative of CD per degree of q cbar/2V (deg); polynomial of degree 6 in alpha (rad), max error 0.00122 on the table</description>
    <sum>
      <value>-0.00025931477</value>
      <product><value>0.00218436912</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>0.0039953259</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>-0.0330026467</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>0.0538303518</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>-0.0346397258</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>0.0078874295</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/CD_dsl">
    <description>CD_dsl: derivative of CD per degree of left stabilator (deg, trailing edge down); polynomial of degree 6 in alpha (rad), max error 0.000876 on the table</description>
    <sum>
      <value>-0.00138605329</value>
      <product><value>0.00904121519</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>0.0119313781</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>-0.0211219769</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>0.0107632579</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>-0.00528140251</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>0.00169526262</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/CD_dsr">
    <description>CD_dsr: derivative of CD per degree of right stabilator (deg, trailing edge down); polynomial of degree 6 in alpha (rad), max error 0.000876 on the table</description>
    <sum>
      <value>-0.00138605329</value>
      <product><value>0.00904121519</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>0.0119313781</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>-0.0211219769</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>0.0107632579</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>-0.00528140251</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>0.00169526262</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/Cm">
    <description>Cm: static part at zero rates and controls (no unit); polynomial of degree 6 in alpha (rad), max error 0.0754 on the table</description>
    <sum>
      <value>0.0280504367</value>
      <product><value>-0.432943094</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>-0.0234471717</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>2.38836338</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>-3.65032405</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>1.56452958</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>-0.122180512</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/Cm_q">
    <description>Cm_q: derivative of Cm per degree of q cbar/2V (deg); polynomial of degree 6 in alpha (rad), max error 0.114 on the table</description>
    <sum>
      <value>-0.0753023598</value>
      <product><value>0.0492259952</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>-0.435442237</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>-0.557589186</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>3.41302263</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>-3.45066041</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>1.02512275</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/Cm_dsl">
    <description>Cm_dsl: derivative of Cm per degree of left stabilator (deg, trailing edge down); polynomial of degree 6 in alpha (rad), max error 0.000632 on the table</description>
    <sum>
      <value>-0.00724917786</value>
      <product><value>-0.00291177852</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>-0.00296655387</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>-0.0064166621</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>0.0614127806</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>-0.0618007593</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>0.0171903147</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/Cm_dsr">
    <description>Cm_dsr: derivative of Cm per degree of right stabilator (deg, trailing edge down); polynomial of degree 6 in alpha (rad), max error 0.000632 on the table</description>
    <sum>
      <value>-0.00724917786</value>
      <product><value>-0.00291177852</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>-0.00296655387</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>-0.0064166621</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>0.0614127806</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>-0.0618007593</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>0.0171903147</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/CY_beta">
    <description>CY_beta: derivative of CY per degree of sideslip (deg); polynomial of degree 6 in alpha (rad), max error 0.00147 on the table</description>
    <sum>
      <value>-0.0185609961</value>
      <product><value>0.000955640833</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>0.034552783</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>-0.0198850091</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>-0.0550129132</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>0.0622709756</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>-0.0176308815</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/CY_p">
    <description>CY_p: derivative of CY per degree of p b/2V (deg); polynomial of degree 6 in alpha (rad), max error 0.00229 on the table</description>
    <sum>
      <value>-0.0004567572</value>
      <product><value>0.0107993196</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>-0.00246062481</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>-0.118759056</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>0.213803574</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>-0.133446164</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>0.0281422349</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/CY_r">
    <description>CY_r: derivative of CY per degree of r b/2V (deg); polynomial of degree 6 in alpha (rad), max error 0.00453 on the table</description>
    <sum>
      <value>0.00415321265</value>
      <product><value>0.00509613449</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>-0.0596731214</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>-0.0856820395</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>0.414885036</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>-0.381568177</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>0.106004914</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/CY_dsl">
    <description>CY_dsl: derivative of CY per degree of left stabilator (deg, trailing edge down); polynomial of degree 6 in alpha (rad), max error 0.000212 on the table</description>
    <sum>
      <value>-0.00114262751</value>
      <product><value>0.00180819093</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>0.00276284557</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>-0.0111762017</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>0.0248224291</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>-0.0218400211</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>0.00607403041</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/CY_dsr">
    <description>CY_dsr: derivative of CY per degree of right stabilator (deg, trailing edge down); polynomial of degree 6 in alpha (rad), max error 0.000212 on the table</description>
    <sum>
      <value>0.00114262751</value>
      <product><value>-0.00180819095</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>-0.00276284552</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>0.011176202</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>-0.0248224302</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>0.0218400221</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>-0.00607403071</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/CY_da">
    <description>CY_da: derivative of CY per degree of aileron (deg); polynomial of degree 6 in alpha (rad), max error 0.000298 on the table</description>
    <sum>
      <value>-0.000572396329</value>
      <product><value>3.99487986e-06</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>0.00486695285</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>0.0102662013</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>-0.0394634546</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>0.0336975829</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>-0.00890006227</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/CY_dr">
    <description>CY_dr: derivative of CY per degree of rudder (deg); polynomial of degree 6 in alpha (rad), max error 0.000332 on the table</description>
    <sum>
      <value>0.00369141116</value>
      <product><value>0.000454400238</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>-0.00832048141</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>-0.0103935822</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>0.0393390319</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>-0.0315832377</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>0.00799853388</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/Cl_beta">
    <description>Cl_beta: derivative of Cl per degree of sideslip (deg); polynomial of degree 6 in alpha (rad), max error 0.000879 on the table</description>
    <sum>
      <value>-0.00112690362</value>
      <product><value>-0.0104246233</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>0.00219463381</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>0.0801446583</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>-0.151236039</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>0.101363778</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>-0.0232921079</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/Cl_p">
    <description>Cl_p: derivative of Cl per degree of p b/2V (deg); polynomial of degree 6 in alpha (rad), max error 0.00483 on the table</description>
    <sum>
      <value>-0.00669886282</value>
      <product><value>0.00593991231</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>-0.00434094995</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>-0.057949148</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>0.150789453</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>-0.125271855</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>0.033807084</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/Cl_r">
    <description>Cl_r: derivative of Cl per degree of r b/2V (deg); polynomial of degree 6 in alpha (rad), max error 0.000822 on the table</description>
    <sum>
      <value>0.00115546822</value>
      <product><value>0.00961012358</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>0.0131395025</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>-0.0420093095</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>0.00797692502</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>0.0212604467</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>-0.00916696645</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/Cl_dsl">
    <description>Cl_dsl: derivative of Cl per degree of left stabilator (deg, trailing edge down); polynomial of degree 4 in alpha (rad), max error 3.71e-05 on the table</description>
    <sum>
      <value>0.000605481578</value>
      <product><value>0.000368219836</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>0.000256488498</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>-0.00168003624</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>0.000764135235</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/Cl_dsr">
    <description>Cl_dsr: derivative of Cl per degree of right stabilator (deg, trailing edge down); polynomial of degree 4 in alpha (rad), max error 3.71e-05 on the table</description>
    <sum>
      <value>-0.000605481578</value>
      <product><value>-0.000368219836</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>-0.000256488498</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>0.00168003624</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>-0.000764135235</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/Cl_da">
    <description>Cl_da: derivative of Cl per degree of aileron (deg); polynomial of degree 6 in alpha (rad), max error 8.56e-05 on the table</description>
    <sum>
      <value>0.00120112255</value>
      <product><value>-0.000154412265</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>-0.00325050505</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>-0.00301063855</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>0.0147114144</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>-0.0125822088</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>0.0032962892</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/Cl_dr">
    <description>Cl_dr: derivative of Cl per degree of rudder (deg); polynomial of degree 6 in alpha (rad), max error 5.59e-05 on the table</description>
    <sum>
      <value>0.000258434438</value>
      <product><value>-5.20131553e-06</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>-0.000501226807</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>-0.00321983416</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>0.00724798491</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>-0.00483874993</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>0.00104223538</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/Cn_beta">
    <description>Cn_beta: derivative of Cn per degree of sideslip (deg); polynomial of degree 6 in alpha (rad), max error 0.000461 on the table</description>
    <sum>
      <value>0.00175053121</value>
      <product><value>0.00240006497</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>-0.0112812934</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>-0.0391259427</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>0.102217275</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>-0.0759749675</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>0.0184099508</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/Cn_p">
    <description>Cn_p: derivative of Cn per degree of p b/2V (deg); polynomial of degree 6 in alpha (rad), max error 0.00109 on the table</description>
    <sum>
      <value>-0.00124147929</value>
      <product><value>0.000512044773</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>0.0077672479</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>0.0120364218</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>-0.0524385303</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>0.0443763817</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>-0.0113433261</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/Cn_r">
    <description>Cn_r: derivative of Cn per degree of r b/2V (deg); polynomial of degree 6 in alpha (rad), max error 0.00104 on the table</description>
    <sum>
      <value>-0.00302070608</value>
      <product><value>0.0055994637</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>-0.0122495617</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>-0.0973563678</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>0.242951492</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>-0.182787076</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>0.0442704379</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/Cn_dsl">
    <description>Cn_dsl: derivative of Cn per degree of left stabilator (deg, trailing edge down); polynomial of degree 4 in alpha (rad), max error 0.000211 on the table</description>
    <sum>
      <value>0.000424712241</value>
      <product><value>-0.000545044054</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>-0.00138543032</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>0.0016977964</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>-0.000926026645</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/Cn_dsr">
    <description>Cn_dsr: derivative of Cn per degree of right stabilator (deg, trailing edge down); polynomial of degree 2 in alpha (rad), max error 0.00013 on the table</description>
    <sum>
      <value>-0.000417661099</value>
      <product><value>0.000404302722</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>0.00104069515</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/Cn_da">
    <description>Cn_da: derivative of Cn per degree of aileron (deg); polynomial of degree 6 in alpha (rad), max error 9.65e-05 on the table</description>
    <sum>
      <value>-2.6786212e-05</value>
      <product><value>-0.000252089064</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>0.000135190254</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>0.00198795364</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>-0.00708338626</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>0.00718325082</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>-0.00219826526</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <function name="aero/harv/Cn_dr">
    <description>Cn_dr: derivative of Cn per degree of rudder (deg); polynomial of degree 6 in alpha (rad), max error 8.23e-05 on the table</description>
    <sum>
      <value>-0.0011945303</value>
      <product><value>0.000148281812</value><property>aero/harv/alpha-fit-rad</property></product>
      <product><value>0.00228671307</value><pow><property>aero/harv/alpha-fit-rad</property><value>2</value></pow></product>
      <product><value>0.000780589718</value><pow><property>aero/harv/alpha-fit-rad</property><value>3</value></pow></product>
      <product><value>-0.00643429774</value><pow><property>aero/harv/alpha-fit-rad</property><value>4</value></pow></product>
      <product><value>0.00549710083</value><pow><property>aero/harv/alpha-fit-rad</property><value>5</value></pow></product>
      <product><value>-0.00143547203</value><pow><property>aero/harv/alpha-fit-rad</property><value>6</value></pow></product>
    </sum>
  </function>
  <axis name="LIFT">
    <function name="aero/force/CL">
      <description>LIFT force from CL (lbf)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>aero/harv/CL</property></product>
    </function>
    <function name="aero/force/CL_q">
      <description>LIFT force from CL_q (lbf)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>aero/harv/CL_q</property><property>aero/harv/q-hat-deg</property></product>
    </function>
    <function name="aero/force/CL_dsl">
      <description>LIFT force from CL_dsl (lbf)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>aero/harv/CL_dsl</property><property>aero/harv/dsl-deg</property></product>
    </function>
    <function name="aero/force/CL_dsr">
      <description>LIFT force from CL_dsr (lbf)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>aero/harv/CL_dsr</property><property>aero/harv/dsr-deg</property></product>
    </function>
  </axis>
  <axis name="DRAG">
    <function name="aero/force/CD0">
      <description>DRAG force from CD0 (lbf)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>aero/harv/CD0</property></product>
    </function>
    <function name="aero/force/CD_q">
      <description>DRAG force from CD_q (lbf)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>aero/harv/CD_q</property><property>aero/harv/q-hat-deg</property></product>
    </function>
    <function name="aero/force/CD_dsl">
      <description>DRAG force from CD_dsl (lbf)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>aero/harv/CD_dsl</property><property>aero/harv/dsl-deg</property></product>
    </function>
    <function name="aero/force/CD_dsr">
      <description>DRAG force from CD_dsr (lbf)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>aero/harv/CD_dsr</property><property>aero/harv/dsr-deg</property></product>
    </function>
  </axis>
  <axis name="SIDE">
    <function name="aero/force/CY_beta">
      <description>SIDE force from CY_beta (lbf)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>aero/harv/CY_beta</property><property>aero/beta-deg</property></product>
    </function>
    <function name="aero/force/CY_p">
      <description>SIDE force from CY_p (lbf)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>aero/harv/CY_p</property><property>aero/harv/p-hat-deg</property></product>
    </function>
    <function name="aero/force/CY_r">
      <description>SIDE force from CY_r (lbf)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>aero/harv/CY_r</property><property>aero/harv/r-hat-deg</property></product>
    </function>
    <function name="aero/force/CY_dsl">
      <description>SIDE force from CY_dsl (lbf)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>aero/harv/CY_dsl</property><property>aero/harv/dsl-deg</property></product>
    </function>
    <function name="aero/force/CY_dsr">
      <description>SIDE force from CY_dsr (lbf)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>aero/harv/CY_dsr</property><property>aero/harv/dsr-deg</property></product>
    </function>
    <function name="aero/force/CY_da">
      <description>SIDE force from CY_da (lbf)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>aero/harv/CY_da</property><property>aero/harv/da-deg</property></product>
    </function>
    <function name="aero/force/CY_dr">
      <description>SIDE force from CY_dr (lbf)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>aero/harv/CY_dr</property><property>aero/harv/dr-deg</property></product>
    </function>
  </axis>
  <axis name="ROLL">
    <function name="aero/moment/Cl_beta">
      <description>ROLL moment from Cl_beta (lbf ft)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>metrics/bw-ft</property><property>aero/harv/Cl_beta</property><property>aero/beta-deg</property></product>
    </function>
    <function name="aero/moment/Cl_p">
      <description>ROLL moment from Cl_p (lbf ft)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>metrics/bw-ft</property><property>aero/harv/Cl_p</property><property>aero/harv/p-hat-deg</property></product>
    </function>
    <function name="aero/moment/Cl_r">
      <description>ROLL moment from Cl_r (lbf ft)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>metrics/bw-ft</property><property>aero/harv/Cl_r</property><property>aero/harv/r-hat-deg</property></product>
    </function>
    <function name="aero/moment/Cl_dsl">
      <description>ROLL moment from Cl_dsl (lbf ft)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>metrics/bw-ft</property><property>aero/harv/Cl_dsl</property><property>aero/harv/dsl-deg</property></product>
    </function>
    <function name="aero/moment/Cl_dsr">
      <description>ROLL moment from Cl_dsr (lbf ft)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>metrics/bw-ft</property><property>aero/harv/Cl_dsr</property><property>aero/harv/dsr-deg</property></product>
    </function>
    <function name="aero/moment/Cl_da">
      <description>ROLL moment from Cl_da (lbf ft)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>metrics/bw-ft</property><property>aero/harv/Cl_da</property><property>aero/harv/da-deg</property></product>
    </function>
    <function name="aero/moment/Cl_dr">
      <description>ROLL moment from Cl_dr (lbf ft)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>metrics/bw-ft</property><property>aero/harv/Cl_dr</property><property>aero/harv/dr-deg</property></product>
    </function>
  </axis>
  <axis name="PITCH">
    <function name="aero/moment/Cm">
      <description>PITCH moment from Cm (lbf ft)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>metrics/cbarw-ft</property><property>aero/harv/Cm</property></product>
    </function>
    <function name="aero/moment/Cm_q">
      <description>PITCH moment from Cm_q (lbf ft)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>metrics/cbarw-ft</property><property>aero/harv/Cm_q</property><property>aero/harv/q-hat-deg</property></product>
    </function>
    <function name="aero/moment/Cm_dsl">
      <description>PITCH moment from Cm_dsl (lbf ft)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>metrics/cbarw-ft</property><property>aero/harv/Cm_dsl</property><property>aero/harv/dsl-deg</property></product>
    </function>
    <function name="aero/moment/Cm_dsr">
      <description>PITCH moment from Cm_dsr (lbf ft)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>metrics/cbarw-ft</property><property>aero/harv/Cm_dsr</property><property>aero/harv/dsr-deg</property></product>
    </function>
  </axis>
  <axis name="YAW">
    <function name="aero/moment/Cn_beta">
      <description>YAW moment from Cn_beta (lbf ft)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>metrics/bw-ft</property><property>aero/harv/Cn_beta</property><property>aero/beta-deg</property></product>
    </function>
    <function name="aero/moment/Cn_p">
      <description>YAW moment from Cn_p (lbf ft)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>metrics/bw-ft</property><property>aero/harv/Cn_p</property><property>aero/harv/p-hat-deg</property></product>
    </function>
    <function name="aero/moment/Cn_r">
      <description>YAW moment from Cn_r (lbf ft)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>metrics/bw-ft</property><property>aero/harv/Cn_r</property><property>aero/harv/r-hat-deg</property></product>
    </function>
    <function name="aero/moment/Cn_dsl">
      <description>YAW moment from Cn_dsl (lbf ft)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>metrics/bw-ft</property><property>aero/harv/Cn_dsl</property><property>aero/harv/dsl-deg</property></product>
    </function>
    <function name="aero/moment/Cn_dsr">
      <description>YAW moment from Cn_dsr (lbf ft)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>metrics/bw-ft</property><property>aero/harv/Cn_dsr</property><property>aero/harv/dsr-deg</property></product>
    </function>
    <function name="aero/moment/Cn_da">
      <description>YAW moment from Cn_da (lbf ft)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>metrics/bw-ft</property><property>aero/harv/Cn_da</property><property>aero/harv/da-deg</property></product>
    </function>
    <function name="aero/moment/Cn_dr">
      <description>YAW moment from Cn_dr (lbf ft)</description>
      <product><property>aero/qbar-psf</property><property>metrics/Sw-sqft</property><property>metrics/bw-ft</property><property>aero/harv/Cn_dr</property><property>aero/harv/dr-deg</property></product>
    </function>
  </axis>
</aerodynamics>
