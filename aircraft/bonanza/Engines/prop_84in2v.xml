<?xml version="1.0"?>
<!--
  McCauley 2A36C23 / 84B-0 class two-blade constant-speed propeller of the F33A / V35B
  Bonanza (acfc, aircraft/bonanza): diameter 84 in, blade angle 13.3 deg (low) to 29.2 deg
  (high), bonanza.md sections 1 and 4 (TCDS 3A15 as quoted by S1).

  Rotating inertia ixx 3.6 slug ft^2: NOT the propeller alone. bonanza.md s2 gives about 1.8
  for propeller and spinner (the JSBSim propC10v class value, medium confidence); the
  engine's crankshaft, starter ring gear and accessories add a little to it, and the rest is
  a numerical choice. JSBSim's engine steady-state search (FGPropulsion::GetSteadyState,
  run at every throttle change of its trim) integrates the rotor speed by explicit Euler
  with a fixed 0.5 s step: stable only while 0.5 s * dQ/domega / ixx < 2, where dQ/domega
  of the propeller (from C_POWER below, 2,700 rpm, sea level) is about 7 ft lbf s at
  243 ft/s and 10 at 297 ft/s (maximum level speed). With 1.8 the trim failed above
  ~240 ft/s at and below 6,000 ft (measured); 2.4 still failed at 283-297 ft/s at sea
  level; 3.6 keeps the step factor below ~1.6 to 320 ft/s at sea level. ixx sets only the
  rpm transient (time constant ixx / dQ/domega, 0.4-1 s, under the governor) and the
  gyroscopic moment; no steady state, and not the 3-DOF comparison of acfc plant-vs-model
  (propeller quasi-steady there).

  Constant speed: JSBSim governs the blade angle so that the propeller turns at
  minrpm + (maxrpm - minrpm) * fcs/advance-pos-norm; the FCS of bonanza.xml sets the advance
  from fcs/governor-rpm-cmd.

  C_THRUST = T / (rho n^2 D^4) and C_POWER = P / (rho n^3 D^5) against advance ratio
  J = V / (n D) (rows) and blade angle at 0.75 R in deg (columns). They are NOT manufacturer
  data: they were computed by blade-element momentum theory with tools/propeller_tables.py
  (section and planform assumptions are stated there). Peak efficiency is 0.85-0.9; at the
  thesis conditions (J 0.6-0.75) it is 0.78-0.85, close to assumed_model.toml
  propulsion.prop_efficiency = 0.80; static thrust at 2,700 rpm is about 1,100 lbf
  (assumed_model.toml propulsion.static_thrust_lbf).
-->
<propeller name="Bonanza 84 in two-blade constant speed">
  <ixx unit="SLUG*FT2">  3.6 </ixx>
  <diameter unit="IN">  84.0 </diameter>
  <numblades>            2   </numblades>
  <minpitch>            13.3 </minpitch>
  <maxpitch>            29.2 </maxpitch>
  <minrpm>            1500.0 </minrpm>
  <maxrpm>            2700.0 </maxrpm>

  <table name="C_THRUST" type="internal">
    <tableData>
                   12.0     15.0     18.0     21.0     24.0     27.0     30.0
       0.000     0.1072   0.1028   0.0984   0.0939   0.0896   0.0854   0.0814
       0.100     0.0804   0.0985   0.1119   0.1164   0.1151   0.1135   0.1118
       0.200     0.0692   0.0887   0.1043   0.1133   0.1155   0.1149   0.1136
       0.300     0.0557   0.0774   0.0963   0.1096   0.1156   0.1160   0.1151
       0.400     0.0407   0.0633   0.0852   0.1029   0.1139   0.1172   0.1168
       0.500     0.0243   0.0477   0.0707   0.0926   0.1089   0.1172   0.1185
       0.600     0.0067   0.0310   0.0549   0.0783   0.0999   0.1143   0.1197
       0.700    -0.0120   0.0133   0.0382   0.0625   0.0861   0.1071   0.1191
       0.800    -0.0317  -0.0052   0.0207   0.0460   0.0705   0.0944   0.1142
       0.900    -0.0522  -0.0245   0.0025   0.0288   0.0543   0.0791   0.1031
       1.000    -0.0736  -0.0445  -0.0163   0.0111   0.0377   0.0634   0.0883
       1.100    -0.0960  -0.0653  -0.0358  -0.0072   0.0205   0.0472   0.0731
       1.200    -0.1166  -0.0868  -0.0559  -0.0260   0.0028   0.0307   0.0576
       1.300    -0.1354  -0.1096  -0.0766  -0.0454  -0.0153   0.0137   0.0417
       1.400    -0.1523  -0.1309  -0.0979  -0.0653  -0.0339  -0.0037   0.0255
       1.500    -0.1672  -0.1498  -0.1198  -0.0857  -0.0530  -0.0215   0.0089
       1.600    -0.1797  -0.1664  -0.1432  -0.1067  -0.0725  -0.0396  -0.0080
       1.800    -0.2010  -0.1928  -0.1795  -0.1519  -0.1130  -0.0773  -0.0430
       2.000    -0.2225  -0.2143  -0.2054  -0.1907  -0.1554  -0.1166  -0.0794
       2.500    -0.2873  -0.2740  -0.2618  -0.2509  -0.2397  -0.2225  -0.1771
    </tableData>
  </table>
  <table name="C_POWER" type="internal">
    <tableData>
                   12.0     15.0     18.0     21.0     24.0     27.0     30.0
       0.000     0.0166   0.0223   0.0274   0.0328   0.0383   0.0439   0.0494
       0.100     0.0280   0.0383   0.0488   0.0589   0.0657   0.0725   0.0801
       0.200     0.0275   0.0388   0.0507   0.0623   0.0716   0.0791   0.0863
       0.300     0.0255   0.0380   0.0513   0.0642   0.0758   0.0842   0.0916
       0.400     0.0217   0.0351   0.0501   0.0651   0.0791   0.0898   0.0978
       0.500     0.0155   0.0300   0.0463   0.0639   0.0805   0.0946   0.1044
       0.600     0.0067   0.0225   0.0401   0.0592   0.0795   0.0974   0.1108
       0.700    -0.0052   0.0122   0.0313   0.0521   0.0742   0.0970   0.1154
       0.800    -0.0202  -0.0011   0.0198   0.0423   0.0662   0.0914   0.1165
       0.900    -0.0386  -0.0176   0.0053   0.0298   0.0557   0.0828   0.1112
       1.000    -0.0605  -0.0374  -0.0123   0.0143   0.0423   0.0717   0.1022
       1.100    -0.0844  -0.0606  -0.0333  -0.0043   0.0261   0.0579   0.0907
       1.200    -0.1083  -0.0875  -0.0576  -0.0260   0.0069   0.0412   0.0766
       1.300    -0.1311  -0.1169  -0.0854  -0.0511  -0.0154   0.0216   0.0598
       1.400    -0.1514  -0.1444  -0.1168  -0.0796  -0.0409  -0.0010   0.0402
       1.500    -0.1680  -0.1693  -0.1519  -0.1115  -0.0697  -0.0266   0.0176
       1.600    -0.1817  -0.1912  -0.1835  -0.1470  -0.1018  -0.0554  -0.0079
       1.800    -0.2097  -0.2243  -0.2353  -0.2254  -0.1764  -0.1228  -0.0680
       2.000    -0.2394  -0.2557  -0.2728  -0.2837  -0.2652  -0.2035  -0.1408
       2.500    -0.3270  -0.3491  -0.3700  -0.3881  -0.4041  -0.4146  -0.3801
    </tableData>
  </table>

</propeller>
