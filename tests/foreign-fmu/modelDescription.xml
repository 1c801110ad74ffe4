<?xml version="1.0" encoding="UTF-8"?>
<!-- A foreign FMU for the importers' tests (conditioner.c says what it computes). It uses what
     other tools' descriptions contain and the kit's own never do: Enumeration variables and
     types, Integer, Boolean and String simple types, a display unit with an offset, vendor and
     variable annotations, an alias, a Real with a derivative, a Derivatives list, and optional
     attributes and elements left out (no LogCategories, no causality, variability or initial
     on the alias and der_y, no dependencies on some Unknowns). -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Conditioner"
  guid="{8d6c1f2e-5b7a-4c39-9e41-0f3a2b6d7c58}"
  description="Rudder-angle conditioner: a first-order lag with a mode switch, written in C as a foreign test fixture"
  generationTool="hand-written"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="Conditioner"
    canHandleVariableCommunicationStepSize="true"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"/>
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
    <Unit name="K">
      <BaseUnit K="1"/>
      <DisplayUnit name="degC" offset="-273.15"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="rad" displayUnit="deg"/>
    </SimpleType>
    <SimpleType name="Time">
      <Real quantity="Time" unit="s"/>
    </SimpleType>
    <SimpleType name="Count">
      <Integer quantity="Count" min="0"/>
    </SimpleType>
    <SimpleType name="Flag" description="A yes-or-no condition">
      <Boolean/>
    </SimpleType>
    <SimpleType name="Label">
      <String/>
    </SimpleType>
    <SimpleType name="Response" description="How y responds to its target">
      <Enumeration>
        <Item name="lag" value="1" description="first-order lag with time constant T"/>
        <Item name="instant" value="2" description="y takes the target at the end of each step"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Mode" description="Which target y follows">
      <Enumeration quantity="ConditioningMode">
        <Item name="pass" value="1" description="target = u"/>
        <Item name="invert" value="2" description="target = -u"/>
        <Item name="hold" value="3" description="y keeps its value"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Level">
      <Enumeration>
        <Item name="low" value="-1" description="y below -threshold"/>
        <Item name="inside" value="0"/>
        <Item name="high" value="1" description="y above threshold"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.5"/>
  <VendorAnnotations>
    <Tool name="org.example.conditioner">
      <Provenance xmlns="urn:example:provenance" written="by hand">
        <Source file="conditioner.c" language="C"/>
        <Note>Arbitrary vendor XML: importers must skip it.</Note>
      </Provenance>
    </Tool>
  </VendorAnnotations>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="u" valueReference="0" causality="input" variability="continuous" description="Rudder angle to condition">
      <Real declaredType="Angle" start="0"/>
    </ScalarVariable>
    <!-- 2 --><ScalarVariable name="T" valueReference="1" causality="parameter" variability="fixed" description="Time constant of the lag">
      <Real declaredType="Time" start="2" min="0.001"/>
    </ScalarVariable>
    <!-- 3 --><ScalarVariable name="threshold" valueReference="2" causality="parameter" variability="tunable" description="Limit of the level and above outputs">
      <Real declaredType="Angle" start="0.1" min="0"/>
    </ScalarVariable>
    <!-- 4 --><ScalarVariable name="oil_temperature" valueReference="3" causality="parameter" variability="fixed" description="Hydraulic oil temperature (enters no equation)">
      <Real quantity="ThermodynamicTemperature" unit="K" displayUnit="degC" start="313.15" min="0"/>
    </ScalarVariable>
    <!-- 5 --><ScalarVariable name="y" valueReference="4" causality="output" variability="continuous" initial="exact" description="Conditioned rudder angle (the lag's state)">
      <Real declaredType="Angle" start="0" reinit="false"/>
      <Annotations>
        <Tool name="org.example.plot">
          <Trace colour="navy" xmlns="urn:example:plot"><Axis side="left"/></Trace>
        </Tool>
      </Annotations>
    </ScalarVariable>
    <!-- 6 --><ScalarVariable name="der_y" valueReference="5" description="Rate of the lag: (target - y)/T, 0 when holding or instant">
      <Real unit="rad/s" derivative="5"/>
    </ScalarVariable>
    <!-- 7 --><ScalarVariable name="rudder_conditioned" valueReference="4">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <!-- 8 --><ScalarVariable name="response" valueReference="0" causality="parameter" variability="fixed" description="Lag or instant response">
      <Enumeration declaredType="Response" start="1"/>
    </ScalarVariable>
    <!-- 9 --><ScalarVariable name="mode" valueReference="1" causality="input" variability="discrete" description="Pass, invert or hold">
      <Enumeration declaredType="Mode" start="1"/>
    </ScalarVariable>
    <!-- 10 --><ScalarVariable name="steps" valueReference="2" causality="output" variability="discrete" initial="calculated" description="Completed communication steps">
      <Integer declaredType="Count"/>
    </ScalarVariable>
    <!-- 11 --><ScalarVariable name="level" valueReference="3" causality="output" variability="discrete" initial="calculated" description="Where y is against the threshold">
      <Enumeration declaredType="Level" min="-1" max="1"/>
    </ScalarVariable>
    <!-- 12 --><ScalarVariable name="above" valueReference="0" causality="output" variability="discrete" initial="calculated" description="y &gt; threshold">
      <Boolean declaredType="Flag"/>
    </ScalarVariable>
    <!-- 13 --><ScalarVariable name="label" valueReference="0" causality="parameter" variability="fixed" description="A name for the signal">
      <String declaredType="Label" start="rudder"/>
    </ScalarVariable>
    <!-- 14 --><ScalarVariable name="tag" valueReference="1" causality="output" variability="discrete" initial="calculated" description="The label, echoed">
      <String declaredType="Label"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11"/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="14" dependencies=""/>
    </Outputs>
    <Derivatives>
      <Unknown index="6" dependencies="1 5 9"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="6" dependencies="1 2 5 8 9"/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11"/>
      <Unknown index="12" dependencies="3 5"/>
      <Unknown index="14" dependencies="13"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
