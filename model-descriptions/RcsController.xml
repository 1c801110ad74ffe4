<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="RcsController"
  guid="{4160dfd8-167b-4d19-b63a-a036ed43a8c6}"
  description="Reconfigurable control system for ship course-changing/keeping (Omerdic, Roberts and Vukic, IFAC 2002): fuzzy heading autopilot, ANFIS identifier of the healthy steering gear, residual and compensators C1/C2. Sampled at Ts; outputs are held between samples."
  author="Ship steering co-simulation kit"
  version="0.1.0"
  generationTool="ship-cosim xtask"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="RcsController"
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
    <Unit name="1/rad">
      <BaseUnit rad="-1"/>
      <DisplayUnit name="1/deg" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="rad2">
      <BaseUnit rad="2"/>
    </Unit>
    <Unit name="rad2/s">
      <BaseUnit s="-1" rad="2"/>
    </Unit>
    <Unit name="rad2/s3">
      <BaseUnit s="-3" rad="2"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="rad" displayUnit="deg"/>
    </SimpleType>
    <SimpleType name="AngularVelocity">
      <Real quantity="AngularVelocity" unit="rad/s" displayUnit="deg/s"/>
    </SimpleType>
    <SimpleType name="Time">
      <Real quantity="Time" unit="s"/>
    </SimpleType>
    <SimpleType name="Frequency">
      <Real quantity="Frequency" unit="1/s"/>
    </SimpleType>
    <SimpleType name="AngularFrequency">
      <Real quantity="AngularVelocity" unit="rad/s"/>
    </SimpleType>
    <SimpleType name="WaveFilterType">
      <Enumeration>
        <Item name="off" value="1" description="No wave filter: FC1 steers on the measured heading and yaw rate"/>
        <Item name="passive" value="2" description="Fossen and Strand's passive nonlinear observer, reduced to heading"/>
        <Item name="kalman" value="3" description="A Kalman filter on the Nomoto, wave and bias model"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Compensator switched, saturation, rudder sensor fault detected"/>
    <Category name="logCalls" description="A trace of every FMI call"/>
    <Category name="logStatusWarning" description="Warnings (always reported)"/>
    <Category name="logStatusDiscard" description="Discarded steps (always reported)"/>
    <Category name="logStatusError" description="Errors (always reported)"/>
    <Category name="logStatusFatal" description="Fatal errors (always reported)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="300" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="psi" valueReference="0" causality="input" variability="continuous" description="Measured heading of the real ship (continuous, not wrapped)">
      <Real declaredType="Angle" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="r" valueReference="1" causality="input" variability="continuous" description="Measured yaw rate of the real ship">
      <Real declaredType="AngularVelocity" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="delta" valueReference="2" causality="input" variability="continuous" description="Measured actual rudder angle of the real steering gear">
      <Real declaredType="Angle" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="psi_d" valueReference="3" causality="input" variability="continuous" description="Desired heading">
      <Real declaredType="Angle" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="delta_c" valueReference="10" causality="output" variability="discrete" initial="calculated" description="Rudder command to the steering gear: u + c, saturated at hard_over">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="11" causality="output" variability="discrete" initial="calculated" description="Autopilot FC1 command">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <ScalarVariable name="c" valueReference="12" causality="output" variability="discrete" initial="calculated" description="Compensation signal">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <ScalarVariable name="d" valueReference="13" causality="output" variability="discrete" initial="calculated" description="Residual: measured rudder angle minus the ANFIS estimate">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <ScalarVariable name="delta_hat" valueReference="14" causality="output" variability="discrete" initial="calculated" description="ANFIS estimate of the healthy rudder angle">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <ScalarVariable name="psi_ref" valueReference="15" causality="output" variability="discrete" initial="calculated" description="Heading of the reference ship of the lower loop (the real heading under the Noriega-Wang scheme)">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <ScalarVariable name="psi_lf" valueReference="16" causality="output" variability="discrete" initial="calculated" description="The heading FC1 steers on: the wave filter's low-frequency estimate, or the measured heading psi with the filter off">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <ScalarVariable name="r_lf" valueReference="17" causality="output" variability="discrete" initial="calculated" description="The yaw rate FC1 steers on: the wave filter's low-frequency estimate, or the measured yaw rate r with the filter off">
      <Real declaredType="AngularVelocity"/>
    </ScalarVariable>
    <ScalarVariable name="psi_wave_hat" valueReference="18" causality="output" variability="discrete" initial="calculated" description="The wave filter's estimate of the wave-frequency yaw in the measured heading (0 with the filter off)">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <ScalarVariable name="sensor_fault" valueReference="1" causality="output" variability="discrete" initial="calculated" description="The rudder sensor check has detected a rudder sensor fault (latched until the check is switched off or the FMU reset); the compensator is then blocked and c leaks to 0. False with the check off">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="yaw_consistency" valueReference="19" causality="output" variability="discrete" initial="calculated" description="Consistency residual of the rudder sensor check: the yaw rate the measured rudder predicts through the Nomoto model (nomoto_gain, nomoto_time_constant, with the adapted trim) minus the measured yaw rate (r_lf with the wave filter on); positive when the measured rudder says more starboard turn than the ship shows. 0 with the check off">
      <Real declaredType="AngularVelocity"/>
    </ScalarVariable>
    <ScalarVariable name="consistency_sum" valueReference="26" causality="output" variability="discrete" initial="calculated" description="The check's two-sided CUSUM statistic: the heading the ship fell behind (or ran ahead of) the measured rudder's prediction beyond check_allowance; a fault when it exceeds check_threshold. 0 with the check off">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <ScalarVariable name="compensator_on" valueReference="0" causality="parameter" variability="tunable" description="The paper's switch Compensator on/off">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="compensator" valueReference="0" causality="parameter" variability="tunable" description="The paper's Compensator Selector: 1 = C1, 2 = C2">
      <Integer start="1" min="1" max="2"/>
    </ScalarVariable>
    <ScalarVariable name="k1" valueReference="20" causality="parameter" variability="tunable" description="Gain of C1: c(t) = c(t-1) - k1 d(t)">
      <Real start="0.05" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="k2" valueReference="21" causality="parameter" variability="tunable" description="Gain of C2: c(t) = c(t-1) - k2 sgn(d(t)) (d(t) - d(t-1))^2">
      <Real unit="1/rad" displayUnit="1/deg" start="343.77467707849394" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="c_max" valueReference="22" causality="parameter" variability="tunable" description="Bound of |c| (anti-windup)">
      <Real declaredType="Angle" start="0.17453292519943295" min="1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="leak_time" valueReference="23" causality="parameter" variability="tunable" description="Time constant of the leak of c; 0 = no leak">
      <Real declaredType="Time" start="20.0" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gear_lag_limit" valueReference="24" causality="parameter" variability="tunable" description="No increment of c may widen a gap between the last command and the rudder larger than this; 0 = off">
      <Real declaredType="Angle" start="0.03490658503988659" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="c_rate_limit" valueReference="25" causality="parameter" variability="tunable" description="Rate limit of c; 0 = none">
      <Real declaredType="AngularVelocity" start="0.03490658503988659" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="Ts" valueReference="30" causality="parameter" variability="fixed" description="Sample time of the controller (the ANFIS identifier is trained at 0.1 s)">
      <Real declaredType="Time" start="0.1" min="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="scheme" valueReference="1" causality="parameter" variability="fixed" description="Residual scheme: 1 = reference model (paper Fig. 10), 2 = Noriega-Wang (Fig. 9)">
      <Integer start="1" min="1" max="2"/>
    </ScalarVariable>
    <ScalarVariable name="error_scale" valueReference="31" causality="parameter" variability="fixed" description="Heading error at which the fuzzy input saturates (scaling factor)">
      <Real declaredType="Angle" start="0.09599310885968812" min="1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="yaw_rate_scale" valueReference="32" causality="parameter" variability="fixed" description="Yaw rate at which the fuzzy input saturates (scaling factor)">
      <Real declaredType="AngularVelocity" start="0.009599310885968814" min="1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="output_scale" valueReference="33" causality="parameter" variability="fixed" description="Rudder command of the outermost output singleton (scaling factor)">
      <Real declaredType="Angle" start="0.6108652381980153" min="1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="integral_gain" valueReference="34" causality="parameter" variability="fixed" description="Gain of the gated integral that removes the steady error of the hull's bias">
      <Real declaredType="Frequency" start="0.1" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="integral_limit" valueReference="35" causality="parameter" variability="fixed" description="Bound of the integral part">
      <Real declaredType="Angle" start="0.08726646259971647" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="integral_band" valueReference="36" causality="parameter" variability="fixed" description="The integral runs only while |heading error| is below this">
      <Real declaredType="Angle" start="0.05235987755982989" min="1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="hard_over" valueReference="37" causality="parameter" variability="fixed" description="Rudder limit of the commands">
      <Real declaredType="Angle" start="0.6108652381980153" min="1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="wave_filter" valueReference="2" causality="parameter" variability="tunable" description="Wave filter FC1 steers on: 1 = off (the measurements), 2 = passive observer, 3 = Kalman filter. Switching starts the new filter at the next sample from the measurements">
      <Enumeration declaredType="WaveFilterType" start="1" min="1" max="3"/>
    </ScalarVariable>
    <ScalarVariable name="wave_frequency" valueReference="40" causality="parameter" variability="tunable" description="Centre w0 of the filter's wave model: the encounter frequency of the wave spectrum's peak (default: sea state 5, T0 = 9.7 s, met at 15 kn with the waves 45 deg on the bow). A change keeps the filter's state. At least 0.2 rad/s, so that with the other settings at their defaults every value in range gives the passive observer valid gains">
      <Real declaredType="AngularFrequency" start="0.88" min="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="wave_damping" valueReference="41" causality="parameter" variability="fixed" description="Relative damping lambda of the filter's wave model h(s) = s/(s^2 + 2 lambda w0 s + w0^2)">
      <Real start="0.1" min="1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="nomoto_gain" valueReference="42" causality="parameter" variability="fixed" description="Nomoto gain K of the filter's ship model T r' + r = K (delta + b): the Mariner's from a 10/10 zig-zag at 15 kn">
      <Real declaredType="Frequency" start="0.054" min="1e-9"/>
    </ScalarVariable>
    <ScalarVariable name="nomoto_time_constant" valueReference="43" causality="parameter" variability="fixed" description="Nomoto time constant T of the filter's ship model: the Mariner's from a 10/10 zig-zag at 15 kn">
      <Real declaredType="Time" start="24.0" min="1e-3"/>
    </ScalarVariable>
    <ScalarVariable name="notch_damping" valueReference="44" causality="parameter" variability="fixed" description="Passive observer: relative damping zeta_n of the notch's poles, greater than wave_damping; the notch's depth at w0 is wave_damping/notch_damping">
      <Real start="2.0" min="1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="cutoff_ratio" valueReference="45" causality="parameter" variability="fixed" description="Passive observer: the low-pass cut-off w_c over the wave frequency w0, above 1">
      <Real start="1.1" min="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="observer_bandwidth" valueReference="46" causality="parameter" variability="fixed" description="Passive observer: natural frequency of the low-frequency estimation error (relative damping 0.707), which sets the gains k3 and k4">
      <Real declaredType="AngularFrequency" start="0.15" min="1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="q_wave" valueReference="47" causality="parameter" variability="fixed" description="Kalman filter: intensity of the white noise driving the wave yaw rate">
      <Real unit="rad2/s3" start="3e-5" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_yaw" valueReference="48" causality="parameter" variability="fixed" description="Kalman filter: intensity of the white yaw acceleration the Nomoto model leaves out">
      <Real unit="rad2/s3" start="1e-9" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_bias" valueReference="49" causality="parameter" variability="fixed" description="Kalman filter: intensity of the random walk of the rudder bias b">
      <Real unit="rad2/s" start="3e-4" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="r_heading" valueReference="50" causality="parameter" variability="fixed" description="Kalman filter: variance of the heading measurement">
      <Real unit="rad2" start="1e-6" min="1e-15"/>
    </ScalarVariable>
    <ScalarVariable name="sensor_check" valueReference="2" causality="parameter" variability="tunable" description="Beyond the paper: check the measured rudder against the ship's yaw response and block the compensator on a rudder sensor fault. Switching it starts the check afresh (no fault) at the next sample">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="check_threshold" valueReference="60" causality="parameter" variability="tunable" description="CUSUM threshold h of the rudder sensor check: the heading discrepancy, beyond the allowance, at which the sensor is declared faulty">
      <Real declaredType="Angle" start="0.08726646259971647" min="1e-9"/>
    </ScalarVariable>
    <ScalarVariable name="check_allowance" valueReference="61" causality="parameter" variability="tunable" description="CUSUM allowance nu of the rudder sensor check: the yaw-rate discrepancy tolerated for ever (about half of nomoto_gain times the smallest bias to detect)">
      <Real declaredType="AngularVelocity" start="0.0012" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="trim_time" valueReference="62" causality="parameter" variability="tunable" description="Time constant of the rudder sensor check's trim adaptation (the rudder the ship needs against hull asymmetry, wind and drift); the trim is frozen while the CUSUM statistic is above 0">
      <Real declaredType="Time" start="48.0" min="1e-3"/>
    </ScalarVariable>
    <ScalarVariable name="arming_time" valueReference="63" causality="parameter" variability="tunable" description="The rudder sensor check makes no decision for this long after it starts, while its trim settles (at sea the ship loses speed after the start and needs more rudder against the wind)">
      <Real declaredType="Time" start="200.0" min="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
