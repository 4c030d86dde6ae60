<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="SampledLag" instantiationToken="{713d7a8e-99d9-b68b-c84e-8482533ee130}" description="Test model of the FMI export layer: a first-order lag sampled every t_s" author="knee-rehab project" version="0.1.0" license="MIT OR Apache-2.0" generationTool="knee-rehab model_description 0.1.0" generationDateAndTime="2026-12-13T00:00:00Z" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="SampledLag" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="u" valueReference="1" description="Input angle the lag follows" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0.0"/>
    <Boolean name="enable" valueReference="2" description="Follow u when true, hold y when false" causality="input" variability="discrete" start="true"/>
    <Float64 name="tau" valueReference="3" description="Time constant of the lag" causality="parameter" variability="tunable" initial="exact" unit="s" min="1e-6" start="0.1"/>
    <Float64 name="t_s" valueReference="4" description="Sample period: one update of y per t_s of simulated time" causality="parameter" variability="fixed" initial="exact" unit="s" min="1e-6" max="10.0" start="0.01"/>
    <Float64 name="y0" valueReference="5" description="Value of y before the first sample" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0.0"/>
    <Float64 name="u_max" valueReference="6" description="Largest |u| the model accepts; doStep fails beyond it" causality="parameter" variability="tunable" initial="exact" unit="rad" min="0.0" start="100.0"/>
    <Float64 name="limit" valueReference="7" description="saturated is true when |y| exceeds this" causality="parameter" variability="tunable" initial="exact" unit="rad" displayUnit="deg" min="0.0" start="1.0"/>
    <Float64 name="y" valueReference="8" description="Lag output, held between samples" causality="output" variability="discrete" initial="calculated" unit="rad" displayUnit="deg"/>
    <Int32 name="cycles" valueReference="9" description="Number of samples taken so far" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="saturated" valueReference="10" description="|y| &gt; limit" causality="output" variability="discrete" initial="calculated"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="10" dependencies=""/>
    <InitialUnknown valueReference="8" dependencies=""/>
    <InitialUnknown valueReference="9" dependencies=""/>
    <InitialUnknown valueReference="10" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
