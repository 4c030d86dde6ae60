<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="PatientLeg" guid="{9ee10c3c-35d8-b799-2486-c43144a46778}" description="Virtual patient&apos;s leg on the foot plate: passive hip/knee stiffness and damping, weight of foot and shank, and a voluntary effort of smooth pushes (default: three internal-rotation pushes of the paper&apos;s knee-rotation experiment)" author="knee-rehab project" version="0.1.0" license="MIT OR Apache-2.0" generationTool="knee-rehab model_description 0.1.0" generationDateAndTime="2026-12-13T00:00:00Z" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="PatientLeg" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000.0"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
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
      <DisplayUnit name="ms" factor="1000.0"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: a call that failed, with its reason"/>
    <Category name="logStatusWarning" description="Warnings: a call that succeeded with a caveat"/>
    <Category name="logCalls" description="Every call of the FMI API with its arguments (debug)"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="60.0" stepSize="0.001"/>
  <ModelVariables>
    <!-- Index 1 -->
    <ScalarVariable name="x" valueReference="1" description="Platform pose: x_m" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 2 -->
    <ScalarVariable name="z" valueReference="2" description="Platform pose: z_m" causality="input" variability="continuous">
      <Real unit="m" start="0.75"/>
    </ScalarVariable>
    <!-- Index 3 -->
    <ScalarVariable name="theta" valueReference="3" description="Platform pose: theta" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- Index 4 -->
    <ScalarVariable name="psi" valueReference="4" description="Platform pose: psi" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- Index 5 -->
    <ScalarVariable name="x_dot" valueReference="5" description="Platform velocity: x_m&apos;" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- Index 6 -->
    <ScalarVariable name="z_dot" valueReference="6" description="Platform velocity: z_m&apos;" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- Index 7 -->
    <ScalarVariable name="theta_dot" valueReference="7" description="Platform velocity: theta&apos;" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <!-- Index 8 -->
    <ScalarVariable name="psi_dot" valueReference="8" description="Platform velocity: psi&apos;" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <!-- Index 9 -->
    <ScalarVariable name="Fx_ext" valueReference="101" description="Wrench the limb applies to the platform (generalised force conjugate to x): Fx" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- Index 10 -->
    <ScalarVariable name="Fz_ext" valueReference="102" description="Wrench the limb applies to the platform: Fz" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- Index 11 -->
    <ScalarVariable name="My_ext" valueReference="103" description="Wrench the limb applies to the platform: My (conjugate to theta)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- Index 12 -->
    <ScalarVariable name="Mz_ext" valueReference="104" description="Wrench the limb applies to the platform: Mz (conjugate to psi)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- Index 13 -->
    <ScalarVariable name="Mz_voluntary" valueReference="105" description="The voluntary part of Mz_ext (the patient&apos;s internal-external rotation effort)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- Index 14 -->
    <ScalarVariable name="x_rest" valueReference="201" description="Pose at which the passive joints exert nothing: x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 15 -->
    <ScalarVariable name="z_rest" valueReference="202" description="Rest pose: z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.75"/>
    </ScalarVariable>
    <!-- Index 16 -->
    <ScalarVariable name="theta_rest" valueReference="203" description="Rest pose: theta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- Index 17 -->
    <ScalarVariable name="psi_rest" valueReference="204" description="Rest pose: psi" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- Index 18 -->
    <ScalarVariable name="stiffness_x" valueReference="205" description="Passive hip/knee stiffness seen at the foot: x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0.0" start="100.0"/>
    </ScalarVariable>
    <!-- Index 19 -->
    <ScalarVariable name="stiffness_z" valueReference="206" description="Passive stiffness: z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0.0" start="200.0"/>
    </ScalarVariable>
    <!-- Index 20 -->
    <ScalarVariable name="stiffness_theta" valueReference="207" description="Passive stiffness: theta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- Index 21 -->
    <ScalarVariable name="stiffness_psi" valueReference="208" description="Passive stiffness: psi (knee internal-external rotation)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="5.0"/>
    </ScalarVariable>
    <!-- Index 22 -->
    <ScalarVariable name="damping_x" valueReference="209" description="Passive damping: x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0.0" start="20.0"/>
    </ScalarVariable>
    <!-- Index 23 -->
    <ScalarVariable name="damping_z" valueReference="210" description="Passive damping: z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0.0" start="40.0"/>
    </ScalarVariable>
    <!-- Index 24 -->
    <ScalarVariable name="damping_theta" valueReference="211" description="Passive damping: theta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="0.3"/>
    </ScalarVariable>
    <!-- Index 25 -->
    <ScalarVariable name="damping_psi" valueReference="212" description="Passive damping: psi" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="0.5"/>
    </ScalarVariable>
    <!-- Index 26 -->
    <ScalarVariable name="leg_mass" valueReference="213" description="Mass of foot and shank carried by the plate" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.0" start="2.8"/>
    </ScalarVariable>
    <!-- Index 27 -->
    <ScalarVariable name="com_x" valueReference="214" description="Centre of mass of foot and shank in the mobile frame: x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 28 -->
    <ScalarVariable name="com_z" valueReference="215" description="Centre of mass of foot and shank in the mobile frame: z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.05"/>
    </ScalarVariable>
    <!-- Index 29 -->
    <ScalarVariable name="effort_scale" valueReference="216" description="Factor on every push amplitude (sweeps of the patient&apos;s effort)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.0"/>
    </ScalarVariable>
    <!-- Index 30 -->
    <ScalarVariable name="push_count" valueReference="217" description="Number of push slots in use (0..4)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="3"/>
    </ScalarVariable>
    <!-- Index 31 -->
    <ScalarVariable name="push1_start" valueReference="218" description="Push 1: start time" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="5.0"/>
    </ScalarVariable>
    <!-- Index 32 -->
    <ScalarVariable name="push1_rise" valueReference="219" description="Push 1: half-cosine rise time" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="4.0"/>
    </ScalarVariable>
    <!-- Index 33 -->
    <ScalarVariable name="push1_hold" valueReference="220" description="Push 1: hold time" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="6.0"/>
    </ScalarVariable>
    <!-- Index 34 -->
    <ScalarVariable name="push1_fall" valueReference="221" description="Push 1: half-cosine fall time" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="3.0"/>
    </ScalarVariable>
    <!-- Index 35 -->
    <ScalarVariable name="push1_Fx" valueReference="222" description="Push 1: peak Fx" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- Index 36 -->
    <ScalarVariable name="push1_Fz" valueReference="223" description="Push 1: peak Fz" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- Index 37 -->
    <ScalarVariable name="push1_My" valueReference="224" description="Push 1: peak My" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 38 -->
    <ScalarVariable name="push1_Mz" valueReference="225" description="Push 1: peak Mz (negative: internal rotation)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="-9.0"/>
    </ScalarVariable>
    <!-- Index 39 -->
    <ScalarVariable name="push2_start" valueReference="226" description="Push 2: start time" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="22.0"/>
    </ScalarVariable>
    <!-- Index 40 -->
    <ScalarVariable name="push2_rise" valueReference="227" description="Push 2: rise time" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="4.0"/>
    </ScalarVariable>
    <!-- Index 41 -->
    <ScalarVariable name="push2_hold" valueReference="228" description="Push 2: hold time" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="6.0"/>
    </ScalarVariable>
    <!-- Index 42 -->
    <ScalarVariable name="push2_fall" valueReference="229" description="Push 2: fall time" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="3.0"/>
    </ScalarVariable>
    <!-- Index 43 -->
    <ScalarVariable name="push2_Fx" valueReference="230" description="Push 2: peak Fx" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- Index 44 -->
    <ScalarVariable name="push2_Fz" valueReference="231" description="Push 2: peak Fz" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- Index 45 -->
    <ScalarVariable name="push2_My" valueReference="232" description="Push 2: peak My" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 46 -->
    <ScalarVariable name="push2_Mz" valueReference="233" description="Push 2: peak Mz" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="-9.0"/>
    </ScalarVariable>
    <!-- Index 47 -->
    <ScalarVariable name="push3_start" valueReference="234" description="Push 3: start time" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="39.0"/>
    </ScalarVariable>
    <!-- Index 48 -->
    <ScalarVariable name="push3_rise" valueReference="235" description="Push 3: rise time" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="4.0"/>
    </ScalarVariable>
    <!-- Index 49 -->
    <ScalarVariable name="push3_hold" valueReference="236" description="Push 3: hold time" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="6.0"/>
    </ScalarVariable>
    <!-- Index 50 -->
    <ScalarVariable name="push3_fall" valueReference="237" description="Push 3: fall time" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="3.0"/>
    </ScalarVariable>
    <!-- Index 51 -->
    <ScalarVariable name="push3_Fx" valueReference="238" description="Push 3: peak Fx" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- Index 52 -->
    <ScalarVariable name="push3_Fz" valueReference="239" description="Push 3: peak Fz" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- Index 53 -->
    <ScalarVariable name="push3_My" valueReference="240" description="Push 3: peak My" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 54 -->
    <ScalarVariable name="push3_Mz" valueReference="241" description="Push 3: peak Mz" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="-9.0"/>
    </ScalarVariable>
    <!-- Index 55 -->
    <ScalarVariable name="push4_start" valueReference="242" description="Push 4: start time" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 56 -->
    <ScalarVariable name="push4_rise" valueReference="243" description="Push 4: rise time" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 57 -->
    <ScalarVariable name="push4_hold" valueReference="244" description="Push 4: hold time" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 58 -->
    <ScalarVariable name="push4_fall" valueReference="245" description="Push 4: fall time" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 59 -->
    <ScalarVariable name="push4_Fx" valueReference="246" description="Push 4: peak Fx" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- Index 60 -->
    <ScalarVariable name="push4_Fz" valueReference="247" description="Push 4: peak Fz" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- Index 61 -->
    <ScalarVariable name="push4_My" valueReference="248" description="Push 4: peak My" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 62 -->
    <ScalarVariable name="push4_Mz" valueReference="249" description="Push 4: peak Mz" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
