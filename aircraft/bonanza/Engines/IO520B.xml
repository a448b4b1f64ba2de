<?xml version="1.0"?>
<!--
  Continental IO-520-B class, six-cylinder, fuel-injected, normally aspirated piston engine
  of the Beech F33A / V35B Bonanza (acfc, aircraft/bonanza).

  Numbers: bonanza.md section 4 (285 hp at 2,700 rpm, 520 in^3, compression 8.5:1,
  bore 5.25 in x stroke 4.0 in; FAA TCDS 3A15 as quoted by source S1; max manifold pressure
  29.6 inHg from S3). Same as assumed_model.toml propulsion.power_sl_hp / rated_rpm.
  Element layout follows JSBSim's piston_engine format (FGPiston); JSBSim computes the power
  lapse with altitude from manifold pressure itself, so it is not given here (the assumed
  model uses the Gagg-Ferrar lapse instead: one of the plant/model mismatches).
-->
<piston_engine name="IO520B">
  <minmp unit="INHG">          10.0 </minmp>          <!-- closed-throttle manifold pressure (estimate) -->
  <maxmp unit="INHG">          29.6 </maxmp>          <!-- bonanza.md s4, S3 -->
  <displacement unit="IN3">   520.0 </displacement>   <!-- bonanza.md s4, S1 -->
  <maxhp>                     285.0 </maxhp>          <!-- bonanza.md s4, TCDS 3A15 via S1 -->
  <cycles>                      4.0 </cycles>
  <idlerpm>                   600.0 </idlerpm>        <!-- typical Continental six (estimate) -->
  <maxrpm>                   2700.0 </maxrpm>         <!-- bonanza.md s4, rated rpm -->
  <sparkfaildrop>               0.1 </sparkfaildrop>  <!-- power fraction lost on one magneto -->
  <bore unit="IN">             5.25 </bore>           <!-- bonanza.md s4 -->
  <stroke unit="IN">            4.0 </stroke>         <!-- bonanza.md s4 -->
  <cylinders>                   6.0 </cylinders>
  <compression-ratio>           8.5 </compression-ratio>  <!-- bonanza.md s4, S1 -->
  <ram-air-factor>              1.0 </ram-air-factor>
  <man-press-lag>               0.25 </man-press-lag>  <!-- s, manifold filling time constant -->
</piston_engine>
