<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="SeaState"
  guid="{9709b7ba-2ab6-403b-b337-2fa6ccbbd76b}"
  description="Irregular long-crested waves, wind and current seen from a ship (after Fossen's MSS toolbox): a seeded sum of harmonic wave components from an ITTC, JONSWAP or Torsethaugen spectrum at the encounter frequency, first-order wave-induced yaw, second-order wave drift and Isherwood wind loads (with NORSOK gusts) in the body frame, and the current's body-frame velocity. North-East-Down; headings clockwise from north; waves and wind given by the direction they come FROM, the current by the direction it flows TOWARD. The outputs do not depend on the communication step. Hs = 0, no wind and no current give outputs of exactly 0."
  author="Ship steering co-simulation kit"
  version="0.1.0"
  generationTool="ship-cosim xtask"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="SeaState"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/m">
      <BaseUnit m="-1" rad="1"/>
      <DisplayUnit name="deg/m" factor="57.29577951308232"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="kn" factor="1.9438444924406046"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="rad" displayUnit="deg"/>
    </SimpleType>
    <SimpleType name="AngularVelocity">
      <Real quantity="AngularVelocity" unit="rad/s" displayUnit="deg/s"/>
    </SimpleType>
    <SimpleType name="YawPerMetre">
      <Real unit="rad/m" displayUnit="deg/m"/>
    </SimpleType>
    <SimpleType name="Length">
      <Real quantity="Length" unit="m"/>
    </SimpleType>
    <SimpleType name="Area">
      <Real quantity="Area" unit="m2"/>
    </SimpleType>
    <SimpleType name="Velocity">
      <Real quantity="Velocity" unit="m/s"/>
    </SimpleType>
    <SimpleType name="Time">
      <Real quantity="Time" unit="s"/>
    </SimpleType>
    <SimpleType name="Force">
      <Real quantity="Force" unit="N"/>
    </SimpleType>
    <SimpleType name="Torque">
      <Real quantity="Torque" unit="N.m"/>
    </SimpleType>
    <SimpleType name="SpectrumType">
      <Enumeration>
        <Item name="ittc_pm" value="1" description="ITTC-modified Pierson-Moskowitz (Hs, modal period T0)"/>
        <Item name="jonswap" value="2" description="JONSWAP (Hs, w0 = 2 pi/T0, gamma) with DNV's normalisation"/>
        <Item name="torsethaugen" value="3" description="Torsethaugen's doubly peaked spectrum (Hs, peak period T0)"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Changes of the wind or the current during the run"/>
    <Category name="logCalls" description="A trace of every FMI call"/>
    <Category name="logStatusWarning" description="Warnings (always reported)"/>
    <Category name="logStatusError" description="Errors (always reported)"/>
    <Category name="logStatusFatal" description="Fatal errors (always reported)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1800" stepSize="0.1"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="psi" valueReference="0" causality="input" variability="continuous" description="Heading of the ship, clockwise from north (NED), not wrapped: from the Mariner's output psi">
      <Real declaredType="Angle" start="0"/>
    </ScalarVariable>
    <!-- 2 --><ScalarVariable name="U" valueReference="1" causality="input" variability="continuous" description="Total speed of the ship through the water sqrt(u^2 + v^2): from the Mariner's output U">
      <Real declaredType="Velocity" displayUnit="kn" start="0" min="0"/>
    </ScalarVariable>
    <!-- 3 --><ScalarVariable name="v" valueReference="2" causality="input" variability="continuous" description="Sway velocity of the ship through the water, positive to starboard: from the Mariner's output v; the surge through the water is sqrt(U^2 - v^2)">
      <Real declaredType="Velocity" start="0"/>
    </ScalarVariable>
    <!-- 4 --><ScalarVariable name="psi_wave" valueReference="10" causality="output" variability="continuous" initial="calculated" description="First-order wave-induced yaw, to be added to the measured heading (psi_m = psi + psi_wave): the wave components through h(s) = K_w s/(s^2 + 2 lambda w_c s + w_c^2) at their encounter frequencies (Fossen 2021, 10.2)">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <!-- 5 --><ScalarVariable name="r_wave" valueReference="26" causality="output" variability="continuous" initial="calculated" description="Rate of the first-order wave-induced yaw, d(psi_wave)/dt, to be added to the measured yaw rate (r_m = r + r_wave): the exact derivative of the harmonic sum, each phase advancing at its encounter frequency">
      <Real declaredType="AngularVelocity"/>
    </ScalarVariable>
    <!-- 6 --><ScalarVariable name="zeta" valueReference="11" causality="output" variability="continuous" initial="calculated" description="Wave elevation at the ship, positive up: the sum of the harmonic components at their encounter phases">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- 7 --><ScalarVariable name="X_ext" valueReference="12" causality="output" variability="continuous" initial="calculated" description="External surge force, body frame, positive forward: second-order wave drift plus wind">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- 8 --><ScalarVariable name="Y_ext" valueReference="13" causality="output" variability="continuous" initial="calculated" description="External sway force, body frame, positive to starboard: second-order wave drift plus wind">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- 9 --><ScalarVariable name="N_ext" valueReference="14" causality="output" variability="continuous" initial="calculated" description="External yaw moment about midships, positive turning the bow to starboard: second-order wave drift plus wind">
      <Real declaredType="Torque"/>
    </ScalarVariable>
    <!-- 10 --><ScalarVariable name="current_u" valueReference="15" causality="output" variability="continuous" initial="calculated" description="Current velocity along the ship's x axis (forward): current_speed cos(current_direction - psi)">
      <Real declaredType="Velocity"/>
    </ScalarVariable>
    <!-- 11 --><ScalarVariable name="current_v" valueReference="16" causality="output" variability="continuous" initial="calculated" description="Current velocity along the ship's y axis (starboard): current_speed sin(current_direction - psi)">
      <Real declaredType="Velocity"/>
    </ScalarVariable>
    <!-- 12 --><ScalarVariable name="X_wind" valueReference="17" causality="output" variability="continuous" initial="calculated" description="Wind part of X_ext (Isherwood 1972, minus the still-air load)">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- 13 --><ScalarVariable name="Y_wind" valueReference="18" causality="output" variability="continuous" initial="calculated" description="Wind part of Y_ext">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- 14 --><ScalarVariable name="N_wind" valueReference="19" causality="output" variability="continuous" initial="calculated" description="Wind part of N_ext">
      <Real declaredType="Torque"/>
    </ScalarVariable>
    <!-- 15 --><ScalarVariable name="X_drift" valueReference="20" causality="output" variability="continuous" initial="calculated" description="Wave-drift part of X_ext: 1/2 rho g E_R B drift_coefficient_x cos(beta), E_R the squared envelope of the reflected waves">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- 16 --><ScalarVariable name="Y_drift" valueReference="21" causality="output" variability="continuous" initial="calculated" description="Wave-drift part of Y_ext: 1/2 rho g E_R L drift_coefficient_y sin(beta)">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- 17 --><ScalarVariable name="N_drift" valueReference="22" causality="output" variability="continuous" initial="calculated" description="Wave-drift part of N_ext: -1/2 rho g E_R L^2 drift_coefficient_n sin(2 beta)">
      <Real declaredType="Torque"/>
    </ScalarVariable>
    <!-- 18 --><ScalarVariable name="wind_speed_relative" valueReference="23" causality="output" variability="continuous" initial="calculated" description="Speed of the relative wind (0 without wind)">
      <Real declaredType="Velocity"/>
    </ScalarVariable>
    <!-- 19 --><ScalarVariable name="wind_angle_relative" valueReference="24" causality="output" variability="continuous" initial="calculated" description="Relative wind angle gamma = -atan2(v_rw, u_rw): 0 from dead ahead, negative from starboard (0 without wind)">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <!-- 20 --><ScalarVariable name="gust_speed" valueReference="25" causality="output" variability="continuous" initial="calculated" description="Gust on top of the mean wind speed (NORSOK spectrum; 0 without gusts)">
      <Real declaredType="Velocity"/>
    </ScalarVariable>
    <!-- 21 --><ScalarVariable name="spectrum" valueReference="3" causality="parameter" variability="fixed" description="Wave spectrum: 1 = ittc_pm (ITTC-modified Pierson-Moskowitz, Hs and modal period T0), 2 = jonswap (Hs, w0 = 2 pi/T0, gamma; DNV-RP-C205), 3 = torsethaugen (two-peaked, Hs and peak period T0)">
      <Enumeration declaredType="SpectrumType" start="1" min="1" max="3"/>
    </ScalarVariable>
    <!-- 22 --><ScalarVariable name="Hs" valueReference="30" causality="parameter" variability="fixed" description="Significant wave height 4 sqrt(m0); 0 is a calm sea">
      <Real declaredType="Length" start="0" min="0"/>
    </ScalarVariable>
    <!-- 23 --><ScalarVariable name="T0" valueReference="31" causality="parameter" variability="fixed" description="Modal (peak) period 2 pi/w0. Validity for Hs &gt; 0: ittc_pm not steeper than DNV's limit and at most 30 s; jonswap 1.25 &lt;= w0 sqrt(Hs) &lt;= 1.75; torsethaugen 2 sqrt(Hs) &lt;= T0 &lt;= 25 s">
      <Real declaredType="Time" start="10" min="0.1"/>
    </ScalarVariable>
    <!-- 24 --><ScalarVariable name="gamma" valueReference="32" causality="parameter" variability="fixed" description="JONSWAP peakedness; outside [1, 7] (0 for instance) DNV's rule gamma(w0 sqrt(Hs)) as in MSS">
      <Real start="3.3"/>
    </ScalarVariable>
    <!-- 25 --><ScalarVariable name="wave_direction" valueReference="33" causality="parameter" variability="fixed" description="Direction the waves come FROM, clockwise from north: wave_direction = psi is head seas">
      <Real declaredType="Angle" start="0"/>
    </ScalarVariable>
    <!-- 26 --><ScalarVariable name="n_components" valueReference="0" causality="parameter" variability="fixed" description="Number of harmonic wave components (frequency bins up to the cut-off, each jittered within its bin)">
      <Integer start="200" min="1" max="100000"/>
    </ScalarVariable>
    <!-- 27 --><ScalarVariable name="cutoff_frequency" valueReference="34" causality="parameter" variability="fixed" description="Highest grid frequency of the wave components; 0 takes 3 w0, otherwise at least 2 w0">
      <Real declaredType="AngularVelocity" start="0" min="0"/>
    </ScalarVariable>
    <!-- 28 --><ScalarVariable name="seed" valueReference="1" causality="parameter" variability="fixed" description="Seed of the random phases and frequency jitters (ChaCha20 stream 0) and of the gusts (stream 1)">
      <Integer start="1"/>
    </ScalarVariable>
    <!-- 29 --><ScalarVariable name="wind_speed" valueReference="35" causality="parameter" variability="tunable" description="Mean wind speed at 10 m (one-hour mean of the NORSOK spectrum)">
      <Real declaredType="Velocity" displayUnit="kn" start="0" min="0"/>
    </ScalarVariable>
    <!-- 30 --><ScalarVariable name="wind_direction" valueReference="36" causality="parameter" variability="tunable" description="Direction the wind comes FROM, clockwise from north">
      <Real declaredType="Angle" start="0"/>
    </ScalarVariable>
    <!-- 31 --><ScalarVariable name="gusts" valueReference="0" causality="parameter" variability="fixed" description="Gusts from the NORSOK (Froya) spectrum on top of the mean wind, 50 seeded components">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 32 --><ScalarVariable name="current_speed" valueReference="37" causality="parameter" variability="tunable" description="Current speed">
      <Real declaredType="Velocity" displayUnit="kn" start="0" min="0"/>
    </ScalarVariable>
    <!-- 33 --><ScalarVariable name="current_direction" valueReference="38" causality="parameter" variability="tunable" description="Direction the current flows TOWARD (the set), clockwise from north">
      <Real declaredType="Angle" start="0"/>
    </ScalarVariable>
    <!-- 34 --><ScalarVariable name="L" valueReference="40" causality="parameter" variability="fixed" description="Length between perpendiculars, for the drift loads (MSS mariner.m: 160.93 m)">
      <Real declaredType="Length" start="160.93" min="1"/>
    </ScalarVariable>
    <!-- 35 --><ScalarVariable name="length_overall" valueReference="41" causality="parameter" variability="fixed" description="Length overall, for Isherwood's coefficients (Mariner class: 171.8 m)">
      <Real declaredType="Length" start="171.8" min="1"/>
    </ScalarVariable>
    <!-- 36 --><ScalarVariable name="beam" valueReference="42" causality="parameter" variability="fixed" description="Beam (Mariner class: 23.2 m)">
      <Real declaredType="Length" start="23.2" min="0.1"/>
    </ScalarVariable>
    <!-- 37 --><ScalarVariable name="lateral_area" valueReference="43" causality="parameter" variability="fixed" description="Lateral projected wind area A_L (Mariner estimate 1600 m2)">
      <Real declaredType="Area" start="1600" min="1"/>
    </ScalarVariable>
    <!-- 38 --><ScalarVariable name="frontal_area" valueReference="44" causality="parameter" variability="fixed" description="Frontal projected wind area A_F (Mariner estimate 370 m2)">
      <Real declaredType="Area" start="370" min="1"/>
    </ScalarVariable>
    <!-- 39 --><ScalarVariable name="superstructure_area" valueReference="45" causality="parameter" variability="fixed" description="Lateral projected area of the superstructure A_SS (Mariner estimate 620 m2)">
      <Real declaredType="Area" start="620" min="0"/>
    </ScalarVariable>
    <!-- 40 --><ScalarVariable name="lateral_perimeter" valueReference="46" causality="parameter" variability="fixed" description="Perimeter S of the lateral projection without the waterline and slender bodies (Mariner estimate 230 m)">
      <Real declaredType="Length" start="230" min="0"/>
    </ScalarVariable>
    <!-- 41 --><ScalarVariable name="lateral_centroid" valueReference="47" causality="parameter" variability="fixed" description="Distance C of the centroid of the lateral projection from the bow (Mariner estimate 88 m)">
      <Real declaredType="Length" start="88" min="0"/>
    </ScalarVariable>
    <!-- 42 --><ScalarVariable name="mast_groups" valueReference="2" causality="parameter" variability="fixed" description="Number M of distinct groups of masts or king posts in the lateral projection (Mariner estimate 4)">
      <Integer start="4" min="0" max="20"/>
    </ScalarVariable>
    <!-- 43 --><ScalarVariable name="wave_yaw_gain" valueReference="50" causality="parameter" variability="fixed" description="Yaw amplitude per metre of wave amplitude at the peak of the yaw filter, k_yaw = |h(j w_c)| (1.2 deg/m: about 1 deg significant yaw amplitude in sea state 5)">
      <Real declaredType="YawPerMetre" start="0.020943951023931952" min="0"/>
    </ScalarVariable>
    <!-- 44 --><ScalarVariable name="wave_yaw_damping" valueReference="51" causality="parameter" variability="fixed" description="Relative damping lambda of the yaw filter (Fossen: about 0.1)">
      <Real start="0.1" min="0.001"/>
    </ScalarVariable>
    <!-- 45 --><ScalarVariable name="drift_coefficient_x" valueReference="52" causality="parameter" variability="fixed" description="Surge drift coefficient C_X (per metre of beam) of the reflected waves: 1, Faltinsen's short-wave limit of a wall-sided hull">
      <Real start="1"/>
    </ScalarVariable>
    <!-- 46 --><ScalarVariable name="drift_coefficient_y" valueReference="53" causality="parameter" variability="fixed" description="Sway drift coefficient C_Y (per metre of length) of the reflected waves: 1, Faltinsen's short-wave limit of a wall-sided hull">
      <Real start="1"/>
    </ScalarVariable>
    <!-- 47 --><ScalarVariable name="drift_coefficient_n" valueReference="54" causality="parameter" variability="fixed" description="Yaw drift coefficient C_N (per L^2): the sway drift force acting C_N / C_Y L = 0.04 L from midships">
      <Real start="0.04"/>
    </ScalarVariable>
    <!-- 48 --><ScalarVariable name="draught" valueReference="55" causality="parameter" variability="fixed" description="Draught T of the hull: each wave component of wave number k drives the drift with the share R(k T) of its amplitude that a fixed vertical wall of this depth reflects (Ursell 1947): short waves all, long ones little (Mariner, loaded: 9.0 m)">
      <Real declaredType="Length" start="9" min="0.1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies="1 2 3"/>
      <Unknown index="8" dependencies="1 2 3"/>
      <Unknown index="9" dependencies="1 2 3"/>
      <Unknown index="10" dependencies="1"/>
      <Unknown index="11" dependencies="1"/>
      <Unknown index="12" dependencies="1 2 3"/>
      <Unknown index="13" dependencies="1 2 3"/>
      <Unknown index="14" dependencies="1 2 3"/>
      <Unknown index="15" dependencies="1"/>
      <Unknown index="16" dependencies="1"/>
      <Unknown index="17" dependencies="1"/>
      <Unknown index="18" dependencies="1 2 3"/>
      <Unknown index="19" dependencies="1 2 3"/>
      <Unknown index="20" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
