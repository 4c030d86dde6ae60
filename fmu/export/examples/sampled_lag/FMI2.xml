<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="SampledLag" guid="{713d7a8e-99d9-b68b-c84e-8482533ee130}" description="Test model of the FMI export layer: a first-order lag sampled every t_s" author="knee-rehab project" version="0.1.0" license="MIT OR Apache-2.0" generationTool="knee-rehab model_description 0.1.0" generationDateAndTime="2026-12-13T00:00:00Z" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="SampledLag" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000.0"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: a call that failed, with its reason"/>
    <Category name="logStatusWarning" description="Warnings: a call that succeeded with a caveat"/>
    <Category name="logCalls" description="Every call of the FMI API with its arguments (debug)"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="1.0" stepSize="0.01"/>
  <ModelVariables>
    <!-- Index 1 -->
    <ScalarVariable name="u" valueReference="1" description="Input angle the lag follows" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- Index 2 -->
    <ScalarVariable name="enable" valueReference="2" description="Follow u when true, hold y when false" causality="input" variability="discrete">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- Index 3 -->
    <ScalarVariable name="tau" valueReference="3" description="Time constant of the lag" causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" min="1e-6" start="0.1"/>
    </ScalarVariable>
    <!-- Index 4 -->
    <ScalarVariable name="t_s" valueReference="4" description="Sample period: one update of y per t_s of simulated time" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-6" max="10.0" start="0.01"/>
    </ScalarVariable>
    <!-- Index 5 -->
    <ScalarVariable name="y0" valueReference="5" description="Value of y before the first sample" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- Index 6 -->
    <ScalarVariable name="u_max" valueReference="6" description="Largest |u| the model accepts; doStep fails beyond it" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad" min="0.0" start="100.0"/>
    </ScalarVariable>
    <!-- Index 7 -->
    <ScalarVariable name="limit" valueReference="7" description="saturated is true when |y| exceeds this" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- Index 8 -->
    <ScalarVariable name="y" valueReference="8" description="Lag output, held between samples" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- Index 9 -->
    <ScalarVariable name="cycles" valueReference="9" description="Number of samples taken so far" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- Index 10 -->
    <ScalarVariable name="saturated" valueReference="10" description="|y| &gt; limit" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
