<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="SteeringGear"
  guid="{4f469c25-1d9c-4000-8162-1a5131c7bf01}"
  description="Two-loop electro-hydraulic ship steering gear (telemotor position servo with a three-position relay, rudder servo with a proportional band and rate limit) with gain faults, after Omerdic, Roberts and Vukic (IFAC 2002). Positive delta_c gives positive delta."
  author="Ship steering co-simulation kit"
  version="0.1.0"
  generationTool="ship-cosim xtask"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="SteeringGear"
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
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Relay switching, fault onsets"/>
    <Category name="logCalls" description="A trace of every FMI call"/>
    <Category name="logStatusWarning" description="Warnings (always reported)"/>
    <Category name="logStatusDiscard" description="Discarded steps (always reported)"/>
    <Category name="logStatusError" description="Errors (always reported)"/>
    <Category name="logStatusFatal" description="Fatal errors (always reported)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="300" stepSize="0.1"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="delta_c" valueReference="0" causality="input" variability="continuous" description="Commanded rudder angle; saturated at +-hard_over; positive to starboard (gives positive yaw rate on the Mariner)">
      <Real declaredType="Angle" start="0"/>
    </ScalarVariable>
    <!-- 2 --><ScalarVariable name="delta" valueReference="1" causality="output" variability="continuous" initial="calculated" description="Actual rudder angle, same sign as delta_c">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <!-- 3 --><ScalarVariable name="delta_t" valueReference="2" causality="output" variability="continuous" initial="calculated" description="Telemotor position (output of loop 1)">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <!-- 4 --><ScalarVariable name="delta_rate" valueReference="3" causality="output" variability="continuous" initial="calculated" description="Rudder rate d(delta)/dt = K2 sat(delta_t - delta, PB)">
      <Real declaredType="AngularVelocity"/>
    </ScalarVariable>
    <!-- 5 --><ScalarVariable name="relay_state" valueReference="0" causality="output" variability="discrete" initial="calculated" description="Telemotor relay: -1 (port), 0 (off), +1 (starboard)">
      <Integer/>
    </ScalarVariable>
    <!-- 6 --><ScalarVariable name="DB" valueReference="10" causality="parameter" variability="fixed" description="Relay dead band (Table 1: 1 deg)">
      <Real declaredType="Angle" start="0.017453292519943295" min="1e-6"/>
    </ScalarVariable>
    <!-- 7 --><ScalarVariable name="H" valueReference="11" causality="parameter" variability="fixed" description="Relay hysteresis (Table 1: 0.8 deg)">
      <Real declaredType="Angle" start="0.013962634015954637" min="1e-6"/>
    </ScalarVariable>
    <!-- 8 --><ScalarVariable name="K1" valueReference="12" causality="parameter" variability="fixed" description="Telemotor speed K1 = K when the relay is on (Table 1: 4 deg/s)">
      <Real declaredType="AngularVelocity" start="0.06981317007977318" min="1e-6"/>
    </ScalarVariable>
    <!-- 9 --><ScalarVariable name="PB" valueReference="13" causality="parameter" variability="fixed" description="Proportional band of the rudder servo (Table 1: 7 deg); K2 = N / PB">
      <Real declaredType="Angle" start="0.12217304763960307" min="1e-6"/>
    </ScalarVariable>
    <!-- 10 --><ScalarVariable name="N" valueReference="14" causality="parameter" variability="fixed" description="Maximum rudder rate of the healthy gear (Table 1: 5 deg/s)">
      <Real declaredType="AngularVelocity" start="0.08726646259971647" min="1e-6"/>
    </ScalarVariable>
    <!-- 11 --><ScalarVariable name="hard_over" valueReference="15" causality="parameter" variability="fixed" description="Mechanical rudder limit (not in the paper; 35 deg is the usual figure)">
      <Real declaredType="Angle" start="0.6108652381980153" min="1e-6"/>
    </ScalarVariable>
    <!-- 12 --><ScalarVariable name="relay_convention" valueReference="1" causality="parameter" variability="fixed" description="Relay thresholds: 1 = hysteresis centred on the dead-band edge, a_on = (DB+H)/2, a_off = (DB-H)/2; 2 = a_on = DB, a_off = DB-H">
      <Integer start="1" min="1" max="2"/>
    </ScalarVariable>
    <!-- 13 --><ScalarVariable name="f1" valueReference="20" causality="parameter" variability="tunable" description="Fault factor of K1: for t &gt;= t1 the telemotor gain is f1*K1 (1 = healthy)">
      <Real start="1" min="0"/>
    </ScalarVariable>
    <!-- 14 --><ScalarVariable name="t1" valueReference="21" causality="parameter" variability="tunable" description="Onset time of the K1 fault">
      <Real declaredType="Time" start="0"/>
    </ScalarVariable>
    <!-- 15 --><ScalarVariable name="f2" valueReference="22" causality="parameter" variability="tunable" description="Fault factor of K2: for t &gt;= t2 the rudder-loop gain is f2*K2, so the maximum rudder rate is f2*N (1 = healthy)">
      <Real start="1" min="0"/>
    </ScalarVariable>
    <!-- 16 --><ScalarVariable name="t2" valueReference="23" causality="parameter" variability="tunable" description="Onset time of the K2 fault">
      <Real declaredType="Time" start="0"/>
    </ScalarVariable>
    <!-- 17 --><ScalarVariable name="rudder_offset" valueReference="24" causality="parameter" variability="tunable" description="Rudder offset fault (a tiller slipped on the rudder stock; not in the paper): for t &gt;= t_offset the rudder, and so delta, stands rudder_offset from where the gear puts it; the gear's loops do not see it (0 = healthy)">
      <Real declaredType="Angle" start="0"/>
    </ScalarVariable>
    <!-- 18 --><ScalarVariable name="t_offset" valueReference="25" causality="parameter" variability="tunable" description="Onset time of the rudder offset fault">
      <Real declaredType="Time" start="0"/>
    </ScalarVariable>
    <!-- 19 --><ScalarVariable name="delta_t_start" valueReference="30" causality="parameter" variability="fixed" description="Telemotor position at the start time">
      <Real declaredType="Angle" start="0"/>
    </ScalarVariable>
    <!-- 20 --><ScalarVariable name="delta_start" valueReference="31" causality="parameter" variability="fixed" description="Rudder angle at the start time">
      <Real declaredType="Angle" start="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2"/>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
