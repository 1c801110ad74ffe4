<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Sensors"
  guid="{7122b44b-8e61-49b0-9b3a-78742e51ab95}"
  description="The ship's sensors between the plant and the controller: gyrocompass (measured heading psi_m from psi + psi_wave), rate gyro (r_m from r + r_wave) and rudder angle indicator (delta_m from delta). Each sensor has a sample rate (10 Hz by default), a quantisation step, white noise, a constant bias and a random-walk drift, with one seed; faults with onset times: gyro freeze, gyro drift, rudder sensor stuck, rudder sensor bias step. With the defaults the outputs are the inputs sampled at 10 Hz and held, bit for bit (direct feedthrough at each sample instant)."
  author="Ship steering co-simulation kit"
  version="0.1.0"
  generationTool="ship-cosim xtask"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="Sensors"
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
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <!-- A random walk's sigma grows with sqrt(t): FMI 2.0 base units have integer exponents,
         so these units carry no BaseUnit. -->
    <Unit name="rad/sqrt(s)">
      <DisplayUnit name="deg/sqrt(s)" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s/sqrt(s)">
      <DisplayUnit name="deg/s/sqrt(s)" factor="57.29577951308232"/>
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
    <SimpleType name="SampleRate">
      <Real quantity="Frequency" unit="Hz"/>
    </SimpleType>
    <SimpleType name="AngleDrift">
      <Real unit="rad/sqrt(s)" displayUnit="deg/sqrt(s)"/>
    </SimpleType>
    <SimpleType name="AngularVelocityDrift">
      <Real unit="rad/s/sqrt(s)" displayUnit="deg/s/sqrt(s)"/>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Sensor events: the onsets of the sensor faults"/>
    <Category name="logCalls" description="A trace of every FMI call"/>
    <Category name="logStatusWarning" description="Warnings (always reported)"/>
    <Category name="logStatusDiscard" description="Discarded steps (always reported)"/>
    <Category name="logStatusError" description="Errors (always reported)"/>
    <Category name="logStatusFatal" description="Fatal errors (always reported)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="300" stepSize="0.1"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="psi" valueReference="0" causality="input" variability="continuous" description="True heading of the ship (the Mariner's psi), clockwise from north; continuous, not wrapped">
      <Real declaredType="Angle" start="0"/>
    </ScalarVariable>
    <!-- 2 --><ScalarVariable name="r" valueReference="1" causality="input" variability="continuous" description="True yaw rate of the ship (the Mariner's r), positive turning to starboard">
      <Real declaredType="AngularVelocity" start="0"/>
    </ScalarVariable>
    <!-- 3 --><ScalarVariable name="delta" valueReference="2" causality="input" variability="continuous" description="True rudder angle (the SteeringGear's delta), positive gives a positive yaw rate">
      <Real declaredType="Angle" start="0"/>
    </ScalarVariable>
    <!-- 4 --><ScalarVariable name="psi_wave" valueReference="3" causality="input" variability="continuous" description="First-order wave-induced yaw (the SeaState's psi_wave), same sign as psi; 0 in calm water">
      <Real declaredType="Angle" start="0"/>
    </ScalarVariable>
    <!-- 5 --><ScalarVariable name="r_wave" valueReference="4" causality="input" variability="continuous" description="Rate of the first-order wave-induced yaw, d(psi_wave)/dt (the SeaState's r_wave); 0 in calm water">
      <Real declaredType="AngularVelocity" start="0"/>
    </ScalarVariable>
    <!-- 6 --><ScalarVariable name="psi_m" valueReference="10" causality="output" variability="discrete" initial="calculated" description="Measured heading (gyrocompass): psi + psi_wave + psi_bias + drift fault + random walk + noise, quantised, sampled at psi_fs and held; not wrapped; exactly psi with the defaults and psi_wave = 0">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <!-- 7 --><ScalarVariable name="r_m" valueReference="11" causality="output" variability="discrete" initial="calculated" description="Measured yaw rate (rate gyro): r + r_wave + r_bias + random walk + noise, quantised, sampled at r_fs and held; exactly r with the defaults and r_wave = 0">
      <Real declaredType="AngularVelocity"/>
    </ScalarVariable>
    <!-- 8 --><ScalarVariable name="delta_m" valueReference="12" causality="output" variability="discrete" initial="calculated" description="Measured rudder angle (rudder angle indicator): delta + delta_bias + bias step + random walk + noise, quantised, sampled at delta_fs and held; it can stick">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <!-- 9 --><ScalarVariable name="psi_bias" valueReference="20" causality="parameter" variability="fixed" description="Constant bias of the gyrocompass, added to psi_m (0 = none)">
      <Real declaredType="Angle" start="0"/>
    </ScalarVariable>
    <!-- 10 --><ScalarVariable name="r_bias" valueReference="21" causality="parameter" variability="fixed" description="Constant bias of the rate gyro, added to r_m (0 = none)">
      <Real declaredType="AngularVelocity" start="0"/>
    </ScalarVariable>
    <!-- 11 --><ScalarVariable name="delta_bias" valueReference="22" causality="parameter" variability="fixed" description="Constant bias of the rudder angle indicator, added to delta_m (0 = none)">
      <Real declaredType="Angle" start="0"/>
    </ScalarVariable>
    <!-- 12 --><ScalarVariable name="psi_fs" valueReference="30" causality="parameter" variability="fixed" description="Sample rate of the gyrocompass: samples at t_k = k/psi_fs, held between; at least 0.001 Hz">
      <Real declaredType="SampleRate" start="10" min="0.001" max="1000"/>
    </ScalarVariable>
    <!-- 13 --><ScalarVariable name="r_fs" valueReference="31" causality="parameter" variability="fixed" description="Sample rate of the rate gyro: samples at t_k = k/r_fs, held between; at least 0.001 Hz">
      <Real declaredType="SampleRate" start="10" min="0.001" max="1000"/>
    </ScalarVariable>
    <!-- 14 --><ScalarVariable name="delta_fs" valueReference="32" causality="parameter" variability="fixed" description="Sample rate of the rudder angle indicator: samples at t_k = k/delta_fs, held between; at least 0.001 Hz">
      <Real declaredType="SampleRate" start="10" min="0.001" max="1000"/>
    </ScalarVariable>
    <!-- 15 --><ScalarVariable name="psi_quantum" valueReference="40" causality="parameter" variability="fixed" description="Quantisation step of the gyrocompass (rounds to the nearest multiple, half away from zero); 0 = none">
      <Real declaredType="Angle" start="0" min="0"/>
    </ScalarVariable>
    <!-- 16 --><ScalarVariable name="r_quantum" valueReference="41" causality="parameter" variability="fixed" description="Quantisation step of the rate gyro (rounds to the nearest multiple, half away from zero); 0 = none">
      <Real declaredType="AngularVelocity" start="0" min="0"/>
    </ScalarVariable>
    <!-- 17 --><ScalarVariable name="delta_quantum" valueReference="42" causality="parameter" variability="fixed" description="Quantisation step of the rudder angle indicator (rounds to the nearest multiple, half away from zero); 0 = none">
      <Real declaredType="Angle" start="0" min="0"/>
    </ScalarVariable>
    <!-- 18 --><ScalarVariable name="psi_sigma" valueReference="50" causality="parameter" variability="fixed" description="Standard deviation of the gyrocompass's white noise, drawn per sample; 0 = none">
      <Real declaredType="Angle" start="0" min="0"/>
    </ScalarVariable>
    <!-- 19 --><ScalarVariable name="r_sigma" valueReference="51" causality="parameter" variability="fixed" description="Standard deviation of the rate gyro's white noise, drawn per sample; 0 = none">
      <Real declaredType="AngularVelocity" start="0" min="0"/>
    </ScalarVariable>
    <!-- 20 --><ScalarVariable name="delta_sigma" valueReference="52" causality="parameter" variability="fixed" description="Standard deviation of the rudder angle indicator's white noise, drawn per sample; 0 = none">
      <Real declaredType="Angle" start="0" min="0"/>
    </ScalarVariable>
    <!-- 21 --><ScalarVariable name="psi_rw_sigma" valueReference="60" causality="parameter" variability="fixed" description="Random-walk drift of the gyrocompass, sigma per sqrt(s): increments N(0, psi_rw_sigma^2/psi_fs) per sample from 0 at the first; 0 = none">
      <Real declaredType="AngleDrift" start="0" min="0"/>
    </ScalarVariable>
    <!-- 22 --><ScalarVariable name="r_rw_sigma" valueReference="61" causality="parameter" variability="fixed" description="Random-walk drift of the rate gyro, sigma per sqrt(s): increments N(0, r_rw_sigma^2/r_fs) per sample from 0 at the first; 0 = none">
      <Real declaredType="AngularVelocityDrift" start="0" min="0"/>
    </ScalarVariable>
    <!-- 23 --><ScalarVariable name="delta_rw_sigma" valueReference="62" causality="parameter" variability="fixed" description="Random-walk drift of the rudder angle indicator, sigma per sqrt(s): increments N(0, delta_rw_sigma^2/delta_fs) per sample from 0 at the first; 0 = none">
      <Real declaredType="AngleDrift" start="0" min="0"/>
    </ScalarVariable>
    <!-- 24 --><ScalarVariable name="seed" valueReference="70" causality="parameter" variability="fixed" description="Seed of the sensor noise; each sensor draws its own streams, and sample k's noise depends on the seed, the sensor and k only">
      <Integer start="0" min="0"/>
    </ScalarVariable>
    <!-- 25 --><ScalarVariable name="psi_freeze" valueReference="80" causality="parameter" variability="tunable" description="Gyro freeze fault: from the first sample at or after psi_freeze_t, psi_m holds its last sample">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 26 --><ScalarVariable name="psi_freeze_t" valueReference="81" causality="parameter" variability="tunable" description="Onset time of the gyro freeze">
      <Real declaredType="Time" start="0"/>
    </ScalarVariable>
    <!-- 27 --><ScalarVariable name="psi_drift_fault" valueReference="82" causality="parameter" variability="tunable" description="Gyro drift fault: a ramp psi_drift_fault*(t_k - psi_drift_fault_t) added to psi_m from its onset; 0 = none">
      <Real declaredType="AngularVelocity" start="0"/>
    </ScalarVariable>
    <!-- 28 --><ScalarVariable name="psi_drift_fault_t" valueReference="83" causality="parameter" variability="tunable" description="Onset time of the gyro drift fault">
      <Real declaredType="Time" start="0"/>
    </ScalarVariable>
    <!-- 29 --><ScalarVariable name="delta_stuck" valueReference="90" causality="parameter" variability="tunable" description="Rudder sensor stuck: from the first sample at or after delta_stuck_t, delta_m holds its last sample">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 30 --><ScalarVariable name="delta_stuck_t" valueReference="91" causality="parameter" variability="tunable" description="Onset time of the stuck rudder sensor">
      <Real declaredType="Time" start="0"/>
    </ScalarVariable>
    <!-- 31 --><ScalarVariable name="delta_bias_step" valueReference="92" causality="parameter" variability="tunable" description="Rudder sensor bias step: added to delta_m from the first sample at or after delta_bias_step_t (a slipped linkage); 0 = none">
      <Real declaredType="Angle" start="0"/>
    </ScalarVariable>
    <!-- 32 --><ScalarVariable name="delta_bias_step_t" valueReference="93" causality="parameter" variability="tunable" description="Onset time of the rudder sensor bias step">
      <Real declaredType="Time" start="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="6" dependencies="1 4"/>
      <Unknown index="7" dependencies="2 5"/>
      <Unknown index="8" dependencies="3"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="6" dependencies="1 4 9 12 15 18 21 24 25 26 27 28"/>
      <Unknown index="7" dependencies="2 5 10 13 16 19 22 24"/>
      <Unknown index="8" dependencies="3 11 14 17 20 23 24 29 30 31 32"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
