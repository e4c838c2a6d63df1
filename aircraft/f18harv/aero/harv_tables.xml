<?xml version="1.0"?>
<!--
  F-18 HARV aerodynamics for JSBSim, written by `harv aero build`: do not edit by hand,
  rebuild from the table instead.
  Source table: harv_aero_alpha.csv (sha256 1f4113e56f9b31072916eb523d3e5e7890bec4ef4c949e17aa21991851d0160c)
  Data: NASA F-18 HARV aerodynamic database (TM-107601 'f18bas' lineage); see
  shared/data/README.md. Coefficients versus alpha only; beta effects linear.
  Form: table (linear interpolation between breakpoints, held at the ends)
  Forces in the wind frame; moments in body axes about AERORP.
-->
<aerodynamics>
  <!-- the alpha range JSBSim's trim searches (see aircraft.aerobuild.TRIM_ALPHA_MAX_DEG) -->
  <alphalimits unit="DEG"><min>-14</min><max>70</max></alphalimits>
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
    <description>CL: static part at zero rates and controls (no unit); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 -1.0386
               -10 -0.880907
                -6 -0.551318
                -2 -0.216206
                 2 0.154461
                 6 0.560857
                10 0.951575
                14 1.24168
                18 1.39786
                22 1.53103
                26 1.6411
                30 1.77724
                34 1.88652
                38 1.8894
                42 1.80975
                46 1.68556
                50 1.57524
                54 1.46011
                58 1.31884
                62 1.17117
                66 1.02151
                70 0.858875
                74 0.685334
                78 0.529482
                82 0.378268
                86 0.229349
                90 0.0910933
      </tableData>
    </table>
  </function>
  <function name="aero/harv/CL_q">
    <description>CL_q: derivative of CL per degree of q cbar/2V (deg); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 0.0787143
               -10 0.0787143
                -6 0.0787144
                -2 0.0788452
                 2 0.0764891
                 6 0.0691587
                10 0.0633554
                14 0.0599084
                18 0.0589049
                22 0.0605629
                26 0.0628755
                30 0.0691587
                34 0.0889245
                38 0.119991
                42 0.147829
                46 0.159698
                50 0.131772
                54 0.103847
                58 0.0921534
                62 0.0879646
                66 0.0863938
                70 0.0863938
                74 0.0849975
                78 0.0825541
                82 0.0797615
                86 0.07662
                90 0.0724312
      </tableData>
    </table>
  </function>
  <function name="aero/harv/CL_dsl">
    <description>CL_dsl: derivative of CL per degree of left stabilator (deg, trailing edge down); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 0.00503735
               -10 0.0053082
                -6 0.00580124
                -2 0.00625003
                 2 0.00676123
                 6 0.00718902
                10 0.00715986
                14 0.00687948
                18 0.00662941
                22 0.00628904
                26 0.00597515
                30 0.00590878
                34 0.00586386
                38 0.00555871
                42 0.00476025
                46 0.0035606
                50 0.00226618
                54 0.00155859
                58 0.00104476
                62 0.000588013
                66 0.000118163
                70 -0.000368531
                74 -0.00110325
                78 -0.00179305
                82 -0.00227413
                86 -0.00248706
                90 -0.00247676
      </tableData>
    </table>
  </function>
  <function name="aero/harv/CL_dsr">
    <description>CL_dsr: derivative of CL per degree of right stabilator (deg, trailing edge down); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 0.00503735
               -10 0.0053082
                -6 0.00580124
                -2 0.00625003
                 2 0.00676123
                 6 0.00718902
                10 0.00715986
                14 0.00687948
                18 0.00662941
                22 0.00628904
                26 0.00597515
                30 0.00590878
                34 0.00586386
                38 0.00555871
                42 0.00476025
                46 0.0035606
                50 0.00226618
                54 0.00155859
                58 0.00104476
                62 0.000588013
                66 0.000118163
                70 -0.000368531
                74 -0.00110325
                78 -0.00179305
                82 -0.00227413
                86 -0.00248706
                90 -0.00247676
      </tableData>
    </table>
  </function>
  <function name="aero/harv/CD0">
    <description>CD0: static part at zero rates and controls (no unit); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 0.227325
               -10 0.170673
                -6 0.0747685
                -2 0.0320977
                 2 0.0279305
                 6 0.0613288
                10 0.154023
                14 0.261263
                18 0.363863
                22 0.486635
                26 0.643989
                30 0.863792
                34 1.08558
                38 1.279
                42 1.47638
                46 1.61911
                50 1.74604
                54 1.84448
                58 1.92402
                62 1.98384
                66 2.02834
                70 2.06708
                74 2.11362
                78 2.15514
                82 2.17363
                86 2.16283
                90 2.12822
      </tableData>
    </table>
  </function>
  <function name="aero/harv/CD_q">
    <description>CD_q: derivative of CD per degree of q cbar/2V (deg); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 1.4874e-16
               -10 -2.21604e-16
                -6 -8.70391e-05
                -2 -0.00077933
                 2 -0.000831959
                 6 -6.6072e-05
                10 0.00133279
                14 0.000167685
                18 5.84481e-06
                22 -9.59697e-17
                26 -6.48262e-17
                30 -2.05428e-16
                34 -2.53047e-16
                38 2.02363e-16
                42 3.51664e-16
                46 8.52635e-16
                50 5.44982e-16
                54 -5.4546e-16
                58 1.14528e-15
                62 -2.50755e-16
                66 8.43503e-16
                70 -8.45493e-16
                74 -2.54842e-15
                78 -7.66583e-16
                82 -3.79368e-16
                86 9.11688e-16
                90 9.07194e-16
      </tableData>
    </table>
  </function>
  <function name="aero/harv/CD_dsl">
    <description>CD_dsl: derivative of CD per degree of left stabilator (deg, trailing edge down); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 -0.00263851
               -10 -0.00242289
                -6 -0.0020096
                -2 -0.00161668
                 2 -0.00111178
                 6 -0.000431951
                10 0.000433892
                14 0.0011152
                18 0.00197203
                22 0.00282682
                26 0.00359917
                30 0.00429851
                34 0.00493824
                38 0.00555955
                42 0.00588711
                46 0.00582388
                50 0.0054944
                54 0.00522574
                58 0.00515071
                62 0.00518088
                66 0.00520101
                70 0.00506911
                74 0.00365306
                78 0.00250369
                82 0.00169598
                86 0.00125007
                90 0.00113131
      </tableData>
    </table>
  </function>
  <function name="aero/harv/CD_dsr">
    <description>CD_dsr: derivative of CD per degree of right stabilator (deg, trailing edge down); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 -0.00263851
               -10 -0.00242289
                -6 -0.0020096
                -2 -0.00161668
                 2 -0.00111178
                 6 -0.000431951
                10 0.000433892
                14 0.0011152
                18 0.00197203
                22 0.00282682
                26 0.00359917
                30 0.00429851
                34 0.00493824
                38 0.00555955
                42 0.00588711
                46 0.00582388
                50 0.0054944
                54 0.00522574
                58 0.00515071
                62 0.00518088
                66 0.00520101
                70 0.00506911
                74 0.00365306
                78 0.00250369
                82 0.00169598
                86 0.00125007
                90 0.00113131
      </tableData>
    </table>
  </function>
  <function name="aero/harv/Cm">
    <description>Cm: static part at zero rates and controls (no unit); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 0.096252
               -10 0.080729
                -6 0.0554066
                -2 0.0280686
                 2 0.00508503
                 6 -0.00661034
                10 -0.0164371
                14 -0.0160245
                18 -0.0586329
                22 -0.0842348
                26 -0.0852663
                30 -0.105573
                34 -0.117061
                38 -0.110115
                42 -0.114069
                46 -0.118398
                50 -0.101818
                54 -0.146057
                58 -0.228343
                62 -0.351592
                66 -0.426319
                70 -0.476887
                74 -0.601749
                78 -0.563499
                82 -0.547688
                86 -0.570013
                90 -0.588038
      </tableData>
    </table>
  </function>
  <function name="aero/harv/Cm_q">
    <description>Cm_q: derivative of Cm per degree of q cbar/2V (deg); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 -0.0868301
               -10 -0.0868301
                -6 -0.0868301
                -2 -0.0865683
                 2 -0.0853902
                 6 -0.0808524
                10 -0.0757473
                14 -0.0723875
                18 -0.07566
                22 -0.0829032
                26 -0.0881828
                30 -0.102364
                34 -0.147655
                38 -0.205556
                42 -0.132732
                46 0.0180642
                50 0.0431969
                54 0.0180642
                58 -0.019635
                62 -0.0650135
                66 -0.100967
                70 -0.0981748
                74 -0.0953822
                78 -0.0925897
                82 -0.0890991
                86 -0.0852593
                90 -0.0824668
      </tableData>
    </table>
  </function>
  <function name="aero/harv/Cm_dsl">
    <description>Cm_dsl: derivative of Cm per degree of left stabilator (deg, trailing edge down); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 -0.00646703
               -10 -0.00658967
                -6 -0.00683004
                -2 -0.00709553
                 2 -0.00745696
                 6 -0.00782965
                10 -0.0080092
                14 -0.00804445
                18 -0.00805054
                22 -0.00800358
                26 -0.00799808
                30 -0.00798872
                34 -0.00779706
                38 -0.00735454
                42 -0.00639032
                46 -0.0050566
                50 -0.00375061
                54 -0.00337707
                58 -0.00303092
                62 -0.00232363
                66 -0.00137503
                70 -0.000813315
                74 -0.000780549
                78 -0.00177291
                82 -0.00235148
                86 -0.00235499
                90 -0.00289985
      </tableData>
    </table>
  </function>
  <function name="aero/harv/Cm_dsr">
    <description>Cm_dsr: derivative of Cm per degree of right stabilator (deg, trailing edge down); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 -0.00646703
               -10 -0.00658967
                -6 -0.00683004
                -2 -0.00709553
                 2 -0.00745696
                 6 -0.00782965
                10 -0.0080092
                14 -0.00804445
                18 -0.00805054
                22 -0.00800358
                26 -0.00799808
                30 -0.00798872
                34 -0.00779706
                38 -0.00735454
                42 -0.00639032
                46 -0.0050566
                50 -0.00375061
                54 -0.00337707
                58 -0.00303092
                62 -0.00232363
                66 -0.00137503
                70 -0.000813315
                74 -0.000780549
                78 -0.00177291
                82 -0.00235148
                86 -0.00235499
                90 -0.00289985
      </tableData>
    </table>
  </function>
  <function name="aero/harv/CY_beta">
    <description>CY_beta: derivative of CY per degree of sideslip (deg); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 -0.0171957
               -10 -0.0171957
                -6 -0.0177407
                -2 -0.0182857
                 2 -0.0184197
                 6 -0.0184159
                10 -0.0187763
                14 -0.0177142
                18 -0.0155057
                22 -0.014098
                26 -0.0128732
                30 -0.0126852
                34 -0.012516
                38 -0.0135594
                42 -0.0140314
                46 -0.0133128
                50 -0.0119496
                54 -0.0130678
                58 -0.0137112
                62 -0.0137528
                66 -0.0133426
                70 -0.0129076
                74 -0.0133076
                78 -0.013832
                82 -0.0137811
                86 -0.0131714
                90 -0.012736
      </tableData>
    </table>
  </function>
  <function name="aero/harv/CY_p">
    <description>CY_p: derivative of CY per degree of p b/2V (deg); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 -0.00106465
               -10 -0.00106465
                -6 -0.00106465
                -2 -0.000863938
                 2 -0.00020944
                 6 0.000414516
                10 0.000580322
                14 0.000532325
                18 0.000453786
                22 0.000222529
                26 -0.000174533
                30 -0.000549779
                34 -0.000942478
                38 -0.00135699
                42 -0.00260752
                46 -0.00439823
                50 -0.00523599
                54 -0.00300197
                58 -0.00165806
                62 -0.000785399
                66 -0.000296706
                70 -0.000436332
                74 -0.000925024
                78 -0.000994838
                82 -0.000925024
                86 -0.000977384
                90 -0.00139626
      </tableData>
    </table>
  </function>
  <function name="aero/harv/CY_r">
    <description>CY_r: derivative of CY per degree of r b/2V (deg); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 0.00269653
               -10 0.00269653
                -6 0.00269653
                -2 0.00289725
                 2 0.00336412
                 6 0.00394444
                10 0.00445932
                14 0.00382227
                18 0.00122609
                22 -0.00161443
                26 -0.00346448
                30 -0.00466876
                34 -0.00536689
                38 -0.00567232
                42 -0.00389208
                46 3.49069e-05
                50 0.00506146
                54 0.00506145
                58 0.00411898
                62 0.00279253
                66 0.0016057
                70 0.0010472
                74 0.000837758
                78 0.000628319
                82 0.000488692
                86 0.000418879
                90 0.000349066
      </tableData>
    </table>
  </function>
  <function name="aero/harv/CY_dsl">
    <description>CY_dsl: derivative of CY per degree of left stabilator (deg, trailing edge down); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 -0.00121826
               -10 -0.00121826
                -6 -0.00121826
                -2 -0.00118543
                 2 -0.00108596
                 6 -0.000969152
                10 -0.000862255
                14 -0.00070281
                18 -0.000498886
                22 -0.0002888
                26 -4.99497e-05
                30 0.000206273
                34 0.000427489
                38 0.000591445
                42 0.000725571
                46 0.000856568
                50 0.00100528
                54 0.0011312
                58 0.00122832
                62 0.00130397
                66 0.00129672
                70 0.00107641
                74 0.000504952
                78 -4.54204e-05
                82 -0.000569973
                86 -0.00100132
                90 -0.00120941
      </tableData>
    </table>
  </function>
  <function name="aero/harv/CY_dsr">
    <description>CY_dsr: derivative of CY per degree of right stabilator (deg, trailing edge down); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 0.00121826
               -10 0.00121826
                -6 0.00121826
                -2 0.00118543
                 2 0.00108596
                 6 0.000969152
                10 0.000862255
                14 0.00070281
                18 0.000498886
                22 0.0002888
                26 4.99497e-05
                30 -0.000206273
                34 -0.000427489
                38 -0.000591445
                42 -0.000725571
                46 -0.000856568
                50 -0.00100528
                54 -0.0011312
                58 -0.00122832
                62 -0.00130397
                66 -0.00129672
                70 -0.00107641
                74 -0.000504952
                78 4.54205e-05
                82 0.000569973
                86 0.00100132
                90 0.00120941
      </tableData>
    </table>
  </function>
  <function name="aero/harv/CY_da">
    <description>CY_da: derivative of CY per degree of aileron (deg); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 -0.000577397
               -10 -0.000577397
                -6 -0.000577397
                -2 -0.00054624
                 2 -0.000460488
                 6 -0.00040675
                10 -0.000416183
                14 -0.000370449
                18 -0.000195515
                22 4.51627e-05
                26 0.00026383
                30 0.000473923
                34 0.000638852
                38 0.000709741
                42 0.000650343
                46 0.000199345
                50 -0.000100616
                54 -0.000148179
                58 -0.000174477
                62 -0.000195743
                66 -0.000218725
                70 -0.000240677
                74 -0.000278179
                78 -0.00030642
                82 -0.000328602
                86 -0.000347581
                90 -0.000365875
      </tableData>
    </table>
  </function>
  <function name="aero/harv/CY_dr">
    <description>CY_dr: derivative of CY per degree of rudder (deg); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 0.0034648
               -10 0.0034648
                -6 0.0034648
                -2 0.00352987
                 2 0.00366813
                 6 0.0037332
                10 0.00366813
                14 0.0034648
                18 0.00308253
                22 0.00257827
                26 0.00211467
                30 0.00179747
                34 0.00159413
                38 0.00147213
                42 0.00150955
                46 0.00159771
                50 0.00148189
                54 0.00125806
                58 0.00104497
                62 0.000972747
                66 0.0010479
                70 0.00115331
                74 0.00110125
                78 0.00101504
                82 0.00104757
                86 0.00115266
                90 0.00108499
      </tableData>
    </table>
  </function>
  <function name="aero/harv/Cl_beta">
    <description>Cl_beta: derivative of Cl per degree of sideslip (deg); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 -3.70196e-05
               -10 -3.70196e-05
                -6 -0.00044152
                -2 -0.000846019
                 2 -0.00127065
                 6 -0.00170123
                10 -0.0021129
                14 -0.00277077
                18 -0.00337291
                22 -0.00347757
                26 -0.00316486
                30 -0.00235754
                34 -0.00122554
                38 -0.00114567
                42 -0.00163756
                46 -0.00222957
                50 -0.00245882
                54 -0.00247686
                58 -0.00244493
                62 -0.00251646
                66 -0.00270976
                70 -0.00290803
                74 -0.00282658
                78 -0.00275756
                82 -0.00270552
                86 -0.00267292
                90 -0.00266024
      </tableData>
    </table>
  </function>
  <function name="aero/harv/Cl_p">
    <description>Cl_p: derivative of Cl per degree of p b/2V (deg); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 -0.00705113
               -10 -0.00705113
                -6 -0.00705113
                -2 -0.00705113
                 2 -0.00705113
                 6 -0.00705113
                10 -0.00624828
                14 -0.00525344
                18 -0.00462512
                22 -0.00385718
                26 -0.00538434
                30 -0.00794125
                34 -0.00868301
                38 -0.00872665
                42 -0.00488692
                46 3.49064e-05
                50 -0.00331613
                54 -0.003735
                58 -0.00404916
                62 -0.00436332
                66 -0.00467748
                70 -0.00488692
                74 -0.00502655
                78 -0.00516617
                82 -0.0053058
                86 -0.00541052
                90 -0.00541052
      </tableData>
    </table>
  </function>
  <function name="aero/harv/Cl_r">
    <description>Cl_r: derivative of Cl per degree of r b/2V (deg); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 0.000214676
               -10 0.000214676
                -6 0.000214676
                -2 0.000585558
                 2 0.00152804
                 6 0.00257087
                10 0.00339117
                14 0.00384496
                18 0.00398895
                22 0.00411549
                26 0.00443401
                30 0.00518886
                34 0.00568192
                38 0.00506669
                42 0.0040736
                46 0.00328122
                50 0.00256214
                54 0.00218515
                58 0.00186052
                62 0.00158127
                66 0.00133692
                70 0.00111352
                74 0.00112748
                78 0.00113097
                82 0.000928515
                86 0.000534071
                90 0.000171042
      </tableData>
    </table>
  </function>
  <function name="aero/harv/Cl_dsl">
    <description>Cl_dsl: derivative of Cl per degree of left stabilator (deg, trailing edge down); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 0.000565136
               -10 0.000565136
                -6 0.000565136
                -2 0.000580368
                 2 0.000612176
                 6 0.000647732
                10 0.000678982
                14 0.000689279
                18 0.000685958
                22 0.000690546
                26 0.000699129
                30 0.000697942
                34 0.000682421
                38 0.000650934
                42 0.000594802
                46 0.000518515
                50 0.000432725
                54 0.00034409
                58 0.000267459
                62 0.000201739
                66 0.000142504
                70 8.19937e-05
                74 2.43887e-05
                78 -5.3275e-06
                82 -2.92725e-05
                86 -5.584e-05
                90 -7.97e-05
      </tableData>
    </table>
  </function>
  <function name="aero/harv/Cl_dsr">
    <description>Cl_dsr: derivative of Cl per degree of right stabilator (deg, trailing edge down); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 -0.000565136
               -10 -0.000565136
                -6 -0.000565136
                -2 -0.000580368
                 2 -0.000612176
                 6 -0.000647732
                10 -0.000678982
                14 -0.000689279
                18 -0.000685958
                22 -0.000690546
                26 -0.000699129
                30 -0.000697942
                34 -0.000682421
                38 -0.000650934
                42 -0.000594802
                46 -0.000518515
                50 -0.000432725
                54 -0.00034409
                58 -0.000267459
                62 -0.000201739
                66 -0.000142504
                70 -8.19937e-05
                74 -2.43887e-05
                78 5.3275e-06
                82 2.92725e-05
                86 5.584e-05
                90 7.97e-05
      </tableData>
    </table>
  </function>
  <function name="aero/harv/Cl_da">
    <description>Cl_da: derivative of Cl per degree of aileron (deg); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 0.00116543
               -10 0.00116543
                -6 0.00116543
                -2 0.00116686
                 2 0.00117021
                 6 0.00117426
                10 0.00114013
                14 0.00104034
                18 0.000840294
                22 0.000631892
                26 0.000523513
                30 0.000456671
                34 0.00038601
                38 0.000320124
                42 0.000281594
                46 0.000256481
                50 0.000233946
                54 0.000211792
                58 0.00019766
                62 0.000186966
                66 0.000174839
                70 0.000156123
                74 9.61564e-05
                78 5.02267e-05
                82 1.77607e-05
                86 -6.6566e-23
                90 -7.15216e-23
      </tableData>
    </table>
  </function>
  <function name="aero/harv/Cl_dr">
    <description>Cl_dr: derivative of Cl per degree of rudder (deg); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 0.000286293
               -10 0.000286293
                -6 0.000286293
                -2 0.000269213
                 2 0.00023912
                 6 0.000218787
                10 0.000210653
                14 0.0002074
                18 0.00018056
                22 0.00012444
                26 6.91333e-05
                30 3.49733e-05
                34 1.87067e-05
                38 4.88e-06
                42 -3.44528e-05
                46 -8.67339e-05
                50 -0.000108661
                54 -7.83403e-05
                58 -2.6352e-05
                62 3.68277e-05
                66 9.48021e-05
                70 0.000125253
                74 9.58432e-05
                78 7.66811e-05
                82 6.73115e-05
                86 6.47088e-05
                90 6.32773e-05
      </tableData>
    </table>
  </function>
  <function name="aero/harv/Cn_beta">
    <description>Cn_beta: derivative of Cn per degree of sideslip (deg); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 0.00142071
               -10 0.00142071
                -6 0.00152521
                -2 0.00162971
                 2 0.00165089
                 6 0.00167084
                10 0.00180024
                14 0.00146016
                18 0.000991781
                22 0.000682316
                26 0.000175902
                30 -0.00109086
                34 -0.0011107
                38 -0.00159428
                42 -0.00188776
                46 -0.00176721
                50 -0.00135917
                54 -0.00152852
                58 -0.00163273
                62 -0.00159147
                66 -0.00144456
                70 -0.0013444
                74 -0.00147796
                78 -0.00160891
                82 -0.00169618
                86 -0.00172843
                90 -0.00173807
      </tableData>
    </table>
  </function>
  <function name="aero/harv/Cn_p">
    <description>Cn_p: derivative of Cn per degree of p b/2V (deg); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 -0.00126406
               -10 -0.00126406
                -6 -0.00126406
                -2 -0.00123533
                 2 -0.00117787
                 6 -0.00112041
                10 -0.000939611
                14 -0.000636739
                18 -0.000247236
                22 0.000100356
                26 0.000370882
                30 0.000458149
                34 0.000397062
                38 0.000248709
                42 0.000233874
                46 0.000418879
                50 0.000698132
                54 0.000977384
                58 -0.0010472
                62 -0.0016057
                66 -0.000324631
                70 -0.000226893
                74 -0.00144164
                78 -0.000698132
                82 -8.81388e-14
                86 -9.39512e-14
                90 -9.9796e-14
      </tableData>
    </table>
  </function>
  <function name="aero/harv/Cn_r">
    <description>Cn_r: derivative of Cn per degree of r b/2V (deg); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 -0.00311978
               -10 -0.00311978
                -6 -0.00311978
                -2 -0.00311105
                 2 -0.00310669
                 6 -0.0031285
                10 -0.0031765
                14 -0.00327686
                18 -0.00346448
                22 -0.00397935
                26 -0.00462949
                30 -0.00514872
                34 -0.00553269
                38 -0.00563741
                42 -0.00553706
                46 -0.00523162
                50 -0.00453349
                54 -0.00397499
                58 -0.00289288
                62 -0.00170606
                66 -0.000693768
                70 4.36324e-06
                74 -0.000693769
                78 -0.00264854
                82 -0.00418443
                86 -0.00481274
                90 -0.00523162
      </tableData>
    </table>
  </function>
  <function name="aero/harv/Cn_dsl">
    <description>Cn_dsl: derivative of Cn per degree of left stabilator (deg, trailing edge down); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 0.00044502
               -10 0.00044502
                -6 0.00044502
                -2 0.000436729
                 2 0.00041769
                 6 0.000394303
                10 0.000358695
                14 0.000282299
                18 0.000166782
                22 6.38125e-05
                26 -7.86875e-06
                30 -9.12188e-05
                34 -0.000204675
                38 -0.000333137
                42 -0.000430339
                46 -0.000476974
                50 -0.000453709
                54 -0.000523318
                58 -0.00064164
                62 -0.000797428
                66 -0.000985781
                70 -0.00120466
                74 -0.0015381
                78 -0.00197276
                82 -0.00231246
                86 -0.00251679
                90 -0.00270661
      </tableData>
    </table>
  </function>
  <function name="aero/harv/Cn_dsr">
    <description>Cn_dsr: derivative of Cn per degree of right stabilator (deg, trailing edge down); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 -0.00044502
               -10 -0.00044502
                -6 -0.00044502
                -2 -0.000436729
                 2 -0.00041769
                 6 -0.000394303
                10 -0.000358695
                14 -0.000282299
                18 -0.000166782
                22 -6.38125e-05
                26 7.86875e-06
                30 9.12188e-05
                34 0.000204675
                38 0.000333137
                42 0.000462771
                46 0.00058967
                50 0.00075791
                54 0.000880937
                58 0.00103114
                62 0.00117862
                66 0.00132721
                70 0.00151793
                74 0.00184599
                78 0.00219195
                82 0.00241929
                86 0.00253951
                90 0.00270661
      </tableData>
    </table>
  </function>
  <function name="aero/harv/Cn_da">
    <description>Cn_da: derivative of Cn per degree of aileron (deg); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 -8.69999e-06
               -10 -8.69999e-06
                -6 -8.69999e-06
                -2 -2.06625e-05
                 2 -3.45825e-05
                 6 -3.93675e-05
                10 -4.785e-05
                14 -6.15525e-05
                18 -7.743e-05
                22 -0.00010266
                26 -0.00013224
                30 -0.000155512
                34 -0.000172042
                38 -0.00018009
                42 -0.000197403
                46 -0.00020532
                50 -0.00024012
                54 -0.000269352
                58 -0.000287796
                62 -0.000302644
                66 -0.000109272
                70 2.45624e-12
                74 8.352e-05
                78 0.00015921
                82 0.00022185
                86 0.0002436
                90 0.000174
      </tableData>
    </table>
  </function>
  <function name="aero/harv/Cn_dr">
    <description>Cn_dr: derivative of Cn per degree of rudder (deg); linear in alpha</description>
    <table>
      <independentVar lookup="row">aero/alpha-deg</independentVar>
      <tableData>
               -14 -0.00115493
               -10 -0.00115493
                -6 -0.00115493
                -2 -0.00116632
                 2 -0.00118177
                 6 -0.00118259
                10 -0.00115656
                14 -0.00108336
                18 -0.00095892
                22 -0.000803573
                26 -0.00068076
                30 -0.000618947
                34 -0.00059048
                38 -0.00058072
                42 -0.000515533
                46 -0.000417092
                50 -0.000372355
                54 -0.000386914
                58 -0.000385538
                62 -0.000351603
                66 -0.000300387
                70 -0.000275612
                74 -0.000270873
                78 -0.0003222
                82 -0.00038471
                86 -0.000423059
                90 -0.000416915
      </tableData>
    </table>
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
