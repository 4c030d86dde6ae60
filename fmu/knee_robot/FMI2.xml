<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="KneeRobot" guid="{d922b0d1-65a4-0cbc-cef2-4dd846975d7f}" description="Simulated 3UPS+RPU knee rehabilitation robot: rigid-body dynamics in the pose coordinates with ball-screw drives (reflected mass, viscous and stick-slip Coulomb friction, end stops), fixed-step RK4, encoders, 120 Hz motion capture and F/T sensor" author="knee-rehab project" version="0.1.0" license="MIT OR Apache-2.0" generationTool="knee-rehab model_description 0.1.0" generationDateAndTime="2026-12-13T00:00:00Z" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="KneeRobot" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="deg">
      <BaseUnit rad="1" factor="0.017453292519943295"/>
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
    <ScalarVariable name="tau1" valueReference="1" description="Actuator force of actuator 1 (q13), positive extends" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- Index 2 -->
    <ScalarVariable name="tau2" valueReference="2" description="Actuator force of actuator 2 (q23)" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- Index 3 -->
    <ScalarVariable name="tau3" valueReference="3" description="Actuator force of actuator 3 (q33)" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- Index 4 -->
    <ScalarVariable name="tau4" valueReference="4" description="Actuator force of actuator 4 (q42)" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- Index 5 -->
    <ScalarVariable name="Fx_ext" valueReference="5" description="Wrench the limb applies to the platform (generalised force conjugate to x): Fx" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- Index 6 -->
    <ScalarVariable name="Fz_ext" valueReference="6" description="Wrench the limb applies to the platform: Fz" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- Index 7 -->
    <ScalarVariable name="My_ext" valueReference="7" description="Wrench the limb applies to the platform: My (conjugate to theta)" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 8 -->
    <ScalarVariable name="Mz_ext" valueReference="8" description="Wrench the limb applies to the platform: Mz (conjugate to psi)" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 9 -->
    <ScalarVariable name="x" valueReference="101" description="True pose: x_m" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 10 -->
    <ScalarVariable name="z" valueReference="102" description="True pose: z_m" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 11 -->
    <ScalarVariable name="theta" valueReference="103" description="True pose: theta" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- Index 12 -->
    <ScalarVariable name="psi" valueReference="104" description="True pose: psi (internal-external rotation)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- Index 13 -->
    <ScalarVariable name="x_dot" valueReference="105" description="True velocity: x_m&apos;" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- Index 14 -->
    <ScalarVariable name="z_dot" valueReference="106" description="True velocity: z_m&apos;" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- Index 15 -->
    <ScalarVariable name="theta_dot" valueReference="107" description="True velocity: theta&apos;" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- Index 16 -->
    <ScalarVariable name="psi_dot" valueReference="108" description="True velocity: psi&apos;" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- Index 17 -->
    <ScalarVariable name="q1" valueReference="109" description="True length of actuator 1 (q13)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 18 -->
    <ScalarVariable name="q2" valueReference="110" description="True length of actuator 2 (q23)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 19 -->
    <ScalarVariable name="q3" valueReference="111" description="True length of actuator 3 (q33)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 20 -->
    <ScalarVariable name="q4" valueReference="112" description="True length of actuator 4 (q42)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 21 -->
    <ScalarVariable name="q1_c" valueReference="113" description="Encoder reading of actuator 1 (quantised)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 22 -->
    <ScalarVariable name="q2_c" valueReference="114" description="Encoder reading of actuator 2 (quantised)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 23 -->
    <ScalarVariable name="q3_c" valueReference="115" description="Encoder reading of actuator 3 (quantised)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 24 -->
    <ScalarVariable name="q4_c" valueReference="116" description="Encoder reading of actuator 4 (quantised)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 25 -->
    <ScalarVariable name="x_c" valueReference="117" description="Motion-capture pose (sampled, noisy, delayed): x" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 26 -->
    <ScalarVariable name="z_c" valueReference="118" description="Motion-capture pose: z" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 27 -->
    <ScalarVariable name="theta_c" valueReference="119" description="Motion-capture pose: theta" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- Index 28 -->
    <ScalarVariable name="psi_c" valueReference="120" description="Motion-capture pose: psi" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- Index 29 -->
    <ScalarVariable name="Fx_c" valueReference="121" description="F/T sensor reading of the limb&apos;s wrench (-Fx_ext plus sensor errors): Fx" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- Index 30 -->
    <ScalarVariable name="Fz_c" valueReference="122" description="F/T sensor reading: Fz" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- Index 31 -->
    <ScalarVariable name="My_c" valueReference="123" description="F/T sensor reading: My" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- Index 32 -->
    <ScalarVariable name="Mz_c" valueReference="124" description="F/T sensor reading: Mz" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- Index 33 -->
    <ScalarVariable name="minOmega" valueReference="125" description="Minimum Omega_ij of the true pose (singularity index)" causality="output" variability="continuous" initial="calculated">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- Index 34 -->
    <ScalarVariable name="detJ" valueReference="126" description="det(dq/dX) of the true pose (changes sign through a Type II singularity)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- Index 35 -->
    <ScalarVariable name="E_kinetic" valueReference="127" description="Kinetic energy of bodies and drives (J = N.m); 0 unless energy_outputs" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- Index 36 -->
    <ScalarVariable name="E_potential" valueReference="128" description="Gravity potential energy plus end-stop spring energy (J = N.m); 0 unless energy_outputs" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- Index 37 -->
    <ScalarVariable name="E_dissipated" valueReference="129" description="Energy dissipated by friction and end-stop dampers since the start (J = N.m)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- Index 38 -->
    <ScalarVariable name="W_in" valueReference="130" description="Work done by tau and the limb&apos;s wrench since the start (J = N.m)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- Index 39 -->
    <ScalarVariable name="x_start" valueReference="201" description="Initial pose (at rest): x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 40 -->
    <ScalarVariable name="z_start" valueReference="202" description="Initial pose: z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.75"/>
    </ScalarVariable>
    <!-- Index 41 -->
    <ScalarVariable name="theta_start" valueReference="203" description="Initial pose: theta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- Index 42 -->
    <ScalarVariable name="psi_start" valueReference="204" description="Initial pose: psi" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- Index 43 -->
    <ScalarVariable name="actuator_mass1" valueReference="205" description="Reflected drive mass of actuator 1: rotor inertia x (2 pi / lead)^2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.0" start="5.921762640653615"/>
    </ScalarVariable>
    <!-- Index 44 -->
    <ScalarVariable name="actuator_mass2" valueReference="206" description="Reflected drive mass of actuator 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.0" start="5.921762640653615"/>
    </ScalarVariable>
    <!-- Index 45 -->
    <ScalarVariable name="actuator_mass3" valueReference="207" description="Reflected drive mass of actuator 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.0" start="5.921762640653615"/>
    </ScalarVariable>
    <!-- Index 46 -->
    <ScalarVariable name="actuator_mass4" valueReference="208" description="Reflected drive mass of actuator 4 (8.6x the transmission ratio)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.0" start="438.19263383261796"/>
    </ScalarVariable>
    <!-- Index 47 -->
    <ScalarVariable name="actuator_damping1" valueReference="209" description="Viscous friction of actuator 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0.0" start="150.0"/>
    </ScalarVariable>
    <!-- Index 48 -->
    <ScalarVariable name="actuator_damping2" valueReference="210" description="Viscous friction of actuator 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0.0" start="150.0"/>
    </ScalarVariable>
    <!-- Index 49 -->
    <ScalarVariable name="actuator_damping3" valueReference="211" description="Viscous friction of actuator 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0.0" start="150.0"/>
    </ScalarVariable>
    <!-- Index 50 -->
    <ScalarVariable name="actuator_damping4" valueReference="212" description="Viscous friction of actuator 4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0.0" start="150.0"/>
    </ScalarVariable>
    <!-- Index 51 -->
    <ScalarVariable name="actuator_coulomb1" valueReference="213" description="Coulomb friction force of actuator 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0.0" start="20.263272615654166"/>
    </ScalarVariable>
    <!-- Index 52 -->
    <ScalarVariable name="actuator_coulomb2" valueReference="214" description="Coulomb friction force of actuator 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0.0" start="20.263272615654166"/>
    </ScalarVariable>
    <!-- Index 53 -->
    <ScalarVariable name="actuator_coulomb3" valueReference="215" description="Coulomb friction force of actuator 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0.0" start="20.263272615654166"/>
    </ScalarVariable>
    <!-- Index 54 -->
    <ScalarVariable name="actuator_coulomb4" valueReference="216" description="Coulomb friction force of actuator 4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0.0" start="174.30772142498205"/>
    </ScalarVariable>
    <!-- Index 55 -->
    <ScalarVariable name="actuator_breakaway1" valueReference="262" description="Breakaway (static) friction of actuator 1: the force a held actuator needs to start, where above its Coulomb force (stick-slip only)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 56 -->
    <ScalarVariable name="actuator_breakaway2" valueReference="263" description="Breakaway (static) friction of actuator 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 57 -->
    <ScalarVariable name="actuator_breakaway3" valueReference="264" description="Breakaway (static) friction of actuator 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 58 -->
    <ScalarVariable name="actuator_breakaway4" valueReference="265" description="Breakaway (static) friction of actuator 4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 59 -->
    <ScalarVariable name="coulomb_velocity" valueReference="217" description="Coulomb model: 0 = stick-slip (exact friction impulse per step), &gt; 0 = smooth F tanh(q&apos;/v) with this velocity" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 60 -->
    <ScalarVariable name="endstop_stiffness" valueReference="218" description="Spring of the stroke end stops beyond q_min / q_max" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0.0" start="2000000.0"/>
    </ScalarVariable>
    <!-- Index 61 -->
    <ScalarVariable name="endstop_damping" valueReference="219" description="Damper of the end stops (acts while penetrating, never pulls)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0.0" start="2000.0"/>
    </ScalarVariable>
    <!-- Index 62 -->
    <ScalarVariable name="q_min1" valueReference="220" description="End stop: minimum length of actuator 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.6537"/>
    </ScalarVariable>
    <!-- Index 63 -->
    <ScalarVariable name="q_min2" valueReference="221" description="End stop: minimum length of actuator 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.6474"/>
    </ScalarVariable>
    <!-- Index 64 -->
    <ScalarVariable name="q_min3" valueReference="222" description="End stop: minimum length of actuator 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.6502"/>
    </ScalarVariable>
    <!-- Index 65 -->
    <ScalarVariable name="q_min4" valueReference="223" description="End stop: minimum length of actuator 4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.549"/>
    </ScalarVariable>
    <!-- Index 66 -->
    <ScalarVariable name="q_max1" valueReference="224" description="End stop: maximum length of actuator 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.9337"/>
    </ScalarVariable>
    <!-- Index 67 -->
    <ScalarVariable name="q_max2" valueReference="225" description="End stop: maximum length of actuator 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.9274"/>
    </ScalarVariable>
    <!-- Index 68 -->
    <ScalarVariable name="q_max3" valueReference="226" description="End stop: maximum length of actuator 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.9302"/>
    </ScalarVariable>
    <!-- Index 69 -->
    <ScalarVariable name="q_max4" valueReference="227" description="End stop: maximum length of actuator 4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.8290000000000001"/>
    </ScalarVariable>
    <!-- Index 70 -->
    <ScalarVariable name="integration_step" valueReference="228" description="Internal fixed RK4 step; a communication step is split into equal steps no longer than this" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-7" max="0.01" start="0.001"/>
    </ScalarVariable>
    <!-- Index 71 -->
    <ScalarVariable name="noise_enabled" valueReference="229" description="Gaussian noise of motion capture and F/T sensor on (quantisation is separate)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- Index 72 -->
    <ScalarVariable name="noise_seed" valueReference="230" description="Seed of the sensor noise (runs with the same seed repeat exactly)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1"/>
    </ScalarVariable>
    <!-- Index 73 -->
    <ScalarVariable name="encoder_quantization" valueReference="231" description="Round the encoder readings to whole counts" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- Index 74 -->
    <ScalarVariable name="encoder_resolution1" valueReference="232" description="Encoder resolution of actuator 1 (m per count)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-12" start="2e-5"/>
    </ScalarVariable>
    <!-- Index 75 -->
    <ScalarVariable name="encoder_resolution2" valueReference="233" description="Encoder resolution of actuator 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-12" start="2e-5"/>
    </ScalarVariable>
    <!-- Index 76 -->
    <ScalarVariable name="encoder_resolution3" valueReference="234" description="Encoder resolution of actuator 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-12" start="2e-5"/>
    </ScalarVariable>
    <!-- Index 77 -->
    <ScalarVariable name="encoder_resolution4" valueReference="235" description="Encoder resolution of actuator 4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-12" start="2.325e-6"/>
    </ScalarVariable>
    <!-- Index 78 -->
    <ScalarVariable name="mocap_rate" valueReference="236" description="Motion-capture frame rate" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.001" start="120.0"/>
    </ScalarVariable>
    <!-- Index 79 -->
    <ScalarVariable name="mocap_latency" valueReference="237" description="Motion capture: delay from a frame&apos;s exposure to its arrival" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.0083"/>
    </ScalarVariable>
    <!-- Index 80 -->
    <ScalarVariable name="mocap_noise_position" valueReference="238" description="Motion capture: standard deviation of x_c and z_c" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.0001"/>
    </ScalarVariable>
    <!-- Index 81 -->
    <ScalarVariable name="mocap_noise_angle" valueReference="239" description="Motion capture: standard deviation of theta_c and psi_c" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.0" start="0.0008726646259971648"/>
    </ScalarVariable>
    <!-- Index 82 -->
    <ScalarVariable name="ft_quantization" valueReference="240" description="Round the F/T readings to the sensor&apos;s resolution" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- Index 83 -->
    <ScalarVariable name="ft_resolution_Fx" valueReference="241" description="F/T resolution of Fx" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="1e-12" start="0.065"/>
    </ScalarVariable>
    <!-- Index 84 -->
    <ScalarVariable name="ft_resolution_Fz" valueReference="242" description="F/T resolution of Fz" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="1e-12" start="0.125"/>
    </ScalarVariable>
    <!-- Index 85 -->
    <ScalarVariable name="ft_resolution_My" valueReference="243" description="F/T resolution of My" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="1e-12" start="0.004"/>
    </ScalarVariable>
    <!-- Index 86 -->
    <ScalarVariable name="ft_resolution_Mz" valueReference="244" description="F/T resolution of Mz" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="1e-12" start="0.004"/>
    </ScalarVariable>
    <!-- Index 87 -->
    <ScalarVariable name="ft_noise_Fx" valueReference="245" description="F/T noise standard deviation of Fx" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0.0" start="0.065"/>
    </ScalarVariable>
    <!-- Index 88 -->
    <ScalarVariable name="ft_noise_Fz" valueReference="246" description="F/T noise standard deviation of Fz" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0.0" start="0.125"/>
    </ScalarVariable>
    <!-- Index 89 -->
    <ScalarVariable name="ft_noise_My" valueReference="247" description="F/T noise standard deviation of My" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0.0" start="0.004"/>
    </ScalarVariable>
    <!-- Index 90 -->
    <ScalarVariable name="ft_noise_Mz" valueReference="248" description="F/T noise standard deviation of Mz" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0.0" start="0.004"/>
    </ScalarVariable>
    <!-- Index 91 -->
    <ScalarVariable name="ft_tare" valueReference="249" description="Bias the F/T sensor on the limb&apos;s wrench at the start of the first step (resting foot reads 0)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- Index 92 -->
    <ScalarVariable name="energy_outputs" valueReference="261" description="Compute E_kinetic and E_potential at every communication point (costs about one dynamics evaluation)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- Index 93 -->
    <ScalarVariable name="R1" valueReference="250" description="Geometry RParam: base radius of limb 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.3"/>
    </ScalarVariable>
    <!-- Index 94 -->
    <ScalarVariable name="R2" valueReference="251" description="Geometry RParam: base radius of limb 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.3"/>
    </ScalarVariable>
    <!-- Index 95 -->
    <ScalarVariable name="R3" valueReference="252" description="Geometry RParam: base radius of limb 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.3"/>
    </ScalarVariable>
    <!-- Index 96 -->
    <ScalarVariable name="d_s" valueReference="253" description="Geometry RParam: offset d_s" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 97 -->
    <ScalarVariable name="beta_FD" valueReference="254" description="Geometry RParam: base angle beta_FD" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.08726646259971647"/>
    </ScalarVariable>
    <!-- Index 98 -->
    <ScalarVariable name="beta_FI" valueReference="255" description="Geometry RParam: base angle beta_FI" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="1.5707963267948966"/>
    </ScalarVariable>
    <!-- Index 99 -->
    <ScalarVariable name="Rm1" valueReference="256" description="Geometry RParam: platform radius of limb 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- Index 100 -->
    <ScalarVariable name="Rm2" valueReference="257" description="Geometry RParam: platform radius of limb 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- Index 101 -->
    <ScalarVariable name="Rm3" valueReference="258" description="Geometry RParam: platform radius of limb 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- Index 102 -->
    <ScalarVariable name="beta_MD" valueReference="259" description="Geometry RParam: platform angle beta_MD" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="1.2217304763960306"/>
    </ScalarVariable>
    <!-- Index 103 -->
    <ScalarVariable name="beta_MI" valueReference="260" description="Geometry RParam: platform angle beta_MI" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.5235987755982988"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
