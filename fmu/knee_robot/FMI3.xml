<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="KneeRobot" instantiationToken="{d922b0d1-65a4-0cbc-cef2-4dd846975d7f}" description="Simulated 3UPS+RPU knee rehabilitation robot: rigid-body dynamics in the pose coordinates with ball-screw drives (reflected mass, viscous and stick-slip Coulomb friction, end stops), fixed-step RK4, encoders, 120 Hz motion capture and F/T sensor" author="knee-rehab project" version="0.1.0" license="MIT OR Apache-2.0" generationTool="knee-rehab model_description 0.1.0" generationDateAndTime="2026-12-13T00:00:00Z" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="KneeRobot" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="tau1" valueReference="1" description="Actuator force of actuator 1 (q13), positive extends" causality="input" variability="continuous" unit="N" start="0.0"/>
    <Float64 name="tau2" valueReference="2" description="Actuator force of actuator 2 (q23)" causality="input" variability="continuous" unit="N" start="0.0"/>
    <Float64 name="tau3" valueReference="3" description="Actuator force of actuator 3 (q33)" causality="input" variability="continuous" unit="N" start="0.0"/>
    <Float64 name="tau4" valueReference="4" description="Actuator force of actuator 4 (q42)" causality="input" variability="continuous" unit="N" start="0.0"/>
    <Float64 name="Fx_ext" valueReference="5" description="Wrench the limb applies to the platform (generalised force conjugate to x): Fx" causality="input" variability="continuous" unit="N" start="0.0"/>
    <Float64 name="Fz_ext" valueReference="6" description="Wrench the limb applies to the platform: Fz" causality="input" variability="continuous" unit="N" start="0.0"/>
    <Float64 name="My_ext" valueReference="7" description="Wrench the limb applies to the platform: My (conjugate to theta)" causality="input" variability="continuous" unit="N.m" start="0.0"/>
    <Float64 name="Mz_ext" valueReference="8" description="Wrench the limb applies to the platform: Mz (conjugate to psi)" causality="input" variability="continuous" unit="N.m" start="0.0"/>
    <Float64 name="x" valueReference="101" description="True pose: x_m" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="z" valueReference="102" description="True pose: z_m" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="theta" valueReference="103" description="True pose: theta" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="psi" valueReference="104" description="True pose: psi (internal-external rotation)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="x_dot" valueReference="105" description="True velocity: x_m&apos;" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="z_dot" valueReference="106" description="True velocity: z_m&apos;" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="theta_dot" valueReference="107" description="True velocity: theta&apos;" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="psi_dot" valueReference="108" description="True velocity: psi&apos;" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s"/>
    <Float64 name="q1" valueReference="109" description="True length of actuator 1 (q13)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="q2" valueReference="110" description="True length of actuator 2 (q23)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="q3" valueReference="111" description="True length of actuator 3 (q33)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="q4" valueReference="112" description="True length of actuator 4 (q42)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="q1_c" valueReference="113" description="Encoder reading of actuator 1 (quantised)" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="q2_c" valueReference="114" description="Encoder reading of actuator 2 (quantised)" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="q3_c" valueReference="115" description="Encoder reading of actuator 3 (quantised)" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="q4_c" valueReference="116" description="Encoder reading of actuator 4 (quantised)" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="x_c" valueReference="117" description="Motion-capture pose (sampled, noisy, delayed): x" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="z_c" valueReference="118" description="Motion-capture pose: z" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="theta_c" valueReference="119" description="Motion-capture pose: theta" causality="output" variability="discrete" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="psi_c" valueReference="120" description="Motion-capture pose: psi" causality="output" variability="discrete" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="Fx_c" valueReference="121" description="F/T sensor reading of the limb&apos;s wrench (-Fx_ext plus sensor errors): Fx" causality="output" variability="discrete" initial="calculated" unit="N"/>
    <Float64 name="Fz_c" valueReference="122" description="F/T sensor reading: Fz" causality="output" variability="discrete" initial="calculated" unit="N"/>
    <Float64 name="My_c" valueReference="123" description="F/T sensor reading: My" causality="output" variability="discrete" initial="calculated" unit="N.m"/>
    <Float64 name="Mz_c" valueReference="124" description="F/T sensor reading: Mz" causality="output" variability="discrete" initial="calculated" unit="N.m"/>
    <Float64 name="minOmega" valueReference="125" description="Minimum Omega_ij of the true pose (singularity index)" causality="output" variability="continuous" initial="calculated" unit="deg"/>
    <Float64 name="detJ" valueReference="126" description="det(dq/dX) of the true pose (changes sign through a Type II singularity)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="E_kinetic" valueReference="127" description="Kinetic energy of bodies and drives (J = N.m); 0 unless energy_outputs" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="E_potential" valueReference="128" description="Gravity potential energy plus end-stop spring energy (J = N.m); 0 unless energy_outputs" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="E_dissipated" valueReference="129" description="Energy dissipated by friction and end-stop dampers since the start (J = N.m)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="W_in" valueReference="130" description="Work done by tau and the limb&apos;s wrench since the start (J = N.m)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="x_start" valueReference="201" description="Initial pose (at rest): x" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.0"/>
    <Float64 name="z_start" valueReference="202" description="Initial pose: z" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.75"/>
    <Float64 name="theta_start" valueReference="203" description="Initial pose: theta" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0.0"/>
    <Float64 name="psi_start" valueReference="204" description="Initial pose: psi" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0.0"/>
    <Float64 name="actuator_mass1" valueReference="205" description="Reflected drive mass of actuator 1: rotor inertia x (2 pi / lead)^2" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0.0" start="5.921762640653615"/>
    <Float64 name="actuator_mass2" valueReference="206" description="Reflected drive mass of actuator 2" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0.0" start="5.921762640653615"/>
    <Float64 name="actuator_mass3" valueReference="207" description="Reflected drive mass of actuator 3" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0.0" start="5.921762640653615"/>
    <Float64 name="actuator_mass4" valueReference="208" description="Reflected drive mass of actuator 4 (8.6x the transmission ratio)" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0.0" start="438.19263383261796"/>
    <Float64 name="actuator_damping1" valueReference="209" description="Viscous friction of actuator 1" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0.0" start="150.0"/>
    <Float64 name="actuator_damping2" valueReference="210" description="Viscous friction of actuator 2" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0.0" start="150.0"/>
    <Float64 name="actuator_damping3" valueReference="211" description="Viscous friction of actuator 3" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0.0" start="150.0"/>
    <Float64 name="actuator_damping4" valueReference="212" description="Viscous friction of actuator 4" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0.0" start="150.0"/>
    <Float64 name="actuator_coulomb1" valueReference="213" description="Coulomb friction force of actuator 1" causality="parameter" variability="fixed" initial="exact" unit="N" min="0.0" start="20.263272615654166"/>
    <Float64 name="actuator_coulomb2" valueReference="214" description="Coulomb friction force of actuator 2" causality="parameter" variability="fixed" initial="exact" unit="N" min="0.0" start="20.263272615654166"/>
    <Float64 name="actuator_coulomb3" valueReference="215" description="Coulomb friction force of actuator 3" causality="parameter" variability="fixed" initial="exact" unit="N" min="0.0" start="20.263272615654166"/>
    <Float64 name="actuator_coulomb4" valueReference="216" description="Coulomb friction force of actuator 4" causality="parameter" variability="fixed" initial="exact" unit="N" min="0.0" start="174.30772142498205"/>
    <Float64 name="actuator_breakaway1" valueReference="262" description="Breakaway (static) friction of actuator 1: the force a held actuator needs to start, where above its Coulomb force (stick-slip only)" causality="parameter" variability="fixed" initial="exact" unit="N" min="0.0" start="0.0"/>
    <Float64 name="actuator_breakaway2" valueReference="263" description="Breakaway (static) friction of actuator 2" causality="parameter" variability="fixed" initial="exact" unit="N" min="0.0" start="0.0"/>
    <Float64 name="actuator_breakaway3" valueReference="264" description="Breakaway (static) friction of actuator 3" causality="parameter" variability="fixed" initial="exact" unit="N" min="0.0" start="0.0"/>
    <Float64 name="actuator_breakaway4" valueReference="265" description="Breakaway (static) friction of actuator 4" causality="parameter" variability="fixed" initial="exact" unit="N" min="0.0" start="0.0"/>
    <Float64 name="coulomb_velocity" valueReference="217" description="Coulomb model: 0 = stick-slip (exact friction impulse per step), &gt; 0 = smooth F tanh(q&apos;/v) with this velocity" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0.0" start="0.0"/>
    <Float64 name="endstop_stiffness" valueReference="218" description="Spring of the stroke end stops beyond q_min / q_max" causality="parameter" variability="fixed" initial="exact" unit="N/m" min="0.0" start="2000000.0"/>
    <Float64 name="endstop_damping" valueReference="219" description="Damper of the end stops (acts while penetrating, never pulls)" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0.0" start="2000.0"/>
    <Float64 name="q_min1" valueReference="220" description="End stop: minimum length of actuator 1" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.6537"/>
    <Float64 name="q_min2" valueReference="221" description="End stop: minimum length of actuator 2" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.6474"/>
    <Float64 name="q_min3" valueReference="222" description="End stop: minimum length of actuator 3" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.6502"/>
    <Float64 name="q_min4" valueReference="223" description="End stop: minimum length of actuator 4" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.549"/>
    <Float64 name="q_max1" valueReference="224" description="End stop: maximum length of actuator 1" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.9337"/>
    <Float64 name="q_max2" valueReference="225" description="End stop: maximum length of actuator 2" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.9274"/>
    <Float64 name="q_max3" valueReference="226" description="End stop: maximum length of actuator 3" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.9302"/>
    <Float64 name="q_max4" valueReference="227" description="End stop: maximum length of actuator 4" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.8290000000000001"/>
    <Float64 name="integration_step" valueReference="228" description="Internal fixed RK4 step; a communication step is split into equal steps no longer than this" causality="parameter" variability="fixed" initial="exact" unit="s" min="1e-7" max="0.01" start="0.001"/>
    <Boolean name="noise_enabled" valueReference="229" description="Gaussian noise of motion capture and F/T sensor on (quantisation is separate)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Int32 name="noise_seed" valueReference="230" description="Seed of the sensor noise (runs with the same seed repeat exactly)" causality="parameter" variability="fixed" initial="exact" start="1"/>
    <Boolean name="encoder_quantization" valueReference="231" description="Round the encoder readings to whole counts" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="encoder_resolution1" valueReference="232" description="Encoder resolution of actuator 1 (m per count)" causality="parameter" variability="fixed" initial="exact" unit="m" min="1e-12" start="2e-5"/>
    <Float64 name="encoder_resolution2" valueReference="233" description="Encoder resolution of actuator 2" causality="parameter" variability="fixed" initial="exact" unit="m" min="1e-12" start="2e-5"/>
    <Float64 name="encoder_resolution3" valueReference="234" description="Encoder resolution of actuator 3" causality="parameter" variability="fixed" initial="exact" unit="m" min="1e-12" start="2e-5"/>
    <Float64 name="encoder_resolution4" valueReference="235" description="Encoder resolution of actuator 4" causality="parameter" variability="fixed" initial="exact" unit="m" min="1e-12" start="2.325e-6"/>
    <Float64 name="mocap_rate" valueReference="236" description="Motion-capture frame rate" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0.001" start="120.0"/>
    <Float64 name="mocap_latency" valueReference="237" description="Motion capture: delay from a frame&apos;s exposure to its arrival" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" start="0.0083"/>
    <Float64 name="mocap_noise_position" valueReference="238" description="Motion capture: standard deviation of x_c and z_c" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.0001"/>
    <Float64 name="mocap_noise_angle" valueReference="239" description="Motion capture: standard deviation of theta_c and psi_c" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="0.0" start="0.0008726646259971648"/>
    <Boolean name="ft_quantization" valueReference="240" description="Round the F/T readings to the sensor&apos;s resolution" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="ft_resolution_Fx" valueReference="241" description="F/T resolution of Fx" causality="parameter" variability="fixed" initial="exact" unit="N" min="1e-12" start="0.065"/>
    <Float64 name="ft_resolution_Fz" valueReference="242" description="F/T resolution of Fz" causality="parameter" variability="fixed" initial="exact" unit="N" min="1e-12" start="0.125"/>
    <Float64 name="ft_resolution_My" valueReference="243" description="F/T resolution of My" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="1e-12" start="0.004"/>
    <Float64 name="ft_resolution_Mz" valueReference="244" description="F/T resolution of Mz" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="1e-12" start="0.004"/>
    <Float64 name="ft_noise_Fx" valueReference="245" description="F/T noise standard deviation of Fx" causality="parameter" variability="fixed" initial="exact" unit="N" min="0.0" start="0.065"/>
    <Float64 name="ft_noise_Fz" valueReference="246" description="F/T noise standard deviation of Fz" causality="parameter" variability="fixed" initial="exact" unit="N" min="0.0" start="0.125"/>
    <Float64 name="ft_noise_My" valueReference="247" description="F/T noise standard deviation of My" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="0.0" start="0.004"/>
    <Float64 name="ft_noise_Mz" valueReference="248" description="F/T noise standard deviation of Mz" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="0.0" start="0.004"/>
    <Boolean name="ft_tare" valueReference="249" description="Bias the F/T sensor on the limb&apos;s wrench at the start of the first step (resting foot reads 0)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Boolean name="energy_outputs" valueReference="261" description="Compute E_kinetic and E_potential at every communication point (costs about one dynamics evaluation)" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="R1" valueReference="250" description="Geometry RParam: base radius of limb 1" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.3"/>
    <Float64 name="R2" valueReference="251" description="Geometry RParam: base radius of limb 2" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.3"/>
    <Float64 name="R3" valueReference="252" description="Geometry RParam: base radius of limb 3" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.3"/>
    <Float64 name="d_s" valueReference="253" description="Geometry RParam: offset d_s" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.0"/>
    <Float64 name="beta_FD" valueReference="254" description="Geometry RParam: base angle beta_FD" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0.08726646259971647"/>
    <Float64 name="beta_FI" valueReference="255" description="Geometry RParam: base angle beta_FI" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="1.5707963267948966"/>
    <Float64 name="Rm1" valueReference="256" description="Geometry RParam: platform radius of limb 1" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.2"/>
    <Float64 name="Rm2" valueReference="257" description="Geometry RParam: platform radius of limb 2" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.2"/>
    <Float64 name="Rm3" valueReference="258" description="Geometry RParam: platform radius of limb 3" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.2"/>
    <Float64 name="beta_MD" valueReference="259" description="Geometry RParam: platform angle beta_MD" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="1.2217304763960306"/>
    <Float64 name="beta_MI" valueReference="260" description="Geometry RParam: platform angle beta_MI" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0.5235987755982988"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="101" dependencies=""/>
    <Output valueReference="102" dependencies=""/>
    <Output valueReference="103" dependencies=""/>
    <Output valueReference="104" dependencies=""/>
    <Output valueReference="105" dependencies=""/>
    <Output valueReference="106" dependencies=""/>
    <Output valueReference="107" dependencies=""/>
    <Output valueReference="108" dependencies=""/>
    <Output valueReference="109" dependencies=""/>
    <Output valueReference="110" dependencies=""/>
    <Output valueReference="111" dependencies=""/>
    <Output valueReference="112" dependencies=""/>
    <Output valueReference="113" dependencies=""/>
    <Output valueReference="114" dependencies=""/>
    <Output valueReference="115" dependencies=""/>
    <Output valueReference="116" dependencies=""/>
    <Output valueReference="117" dependencies=""/>
    <Output valueReference="118" dependencies=""/>
    <Output valueReference="119" dependencies=""/>
    <Output valueReference="120" dependencies=""/>
    <Output valueReference="121" dependencies=""/>
    <Output valueReference="122" dependencies=""/>
    <Output valueReference="123" dependencies=""/>
    <Output valueReference="124" dependencies=""/>
    <Output valueReference="125" dependencies=""/>
    <Output valueReference="126" dependencies=""/>
    <Output valueReference="127" dependencies=""/>
    <Output valueReference="128" dependencies=""/>
    <Output valueReference="129" dependencies=""/>
    <Output valueReference="130" dependencies=""/>
    <InitialUnknown valueReference="101" dependencies=""/>
    <InitialUnknown valueReference="102" dependencies=""/>
    <InitialUnknown valueReference="103" dependencies=""/>
    <InitialUnknown valueReference="104" dependencies=""/>
    <InitialUnknown valueReference="105" dependencies=""/>
    <InitialUnknown valueReference="106" dependencies=""/>
    <InitialUnknown valueReference="107" dependencies=""/>
    <InitialUnknown valueReference="108" dependencies=""/>
    <InitialUnknown valueReference="109" dependencies=""/>
    <InitialUnknown valueReference="110" dependencies=""/>
    <InitialUnknown valueReference="111" dependencies=""/>
    <InitialUnknown valueReference="112" dependencies=""/>
    <InitialUnknown valueReference="113" dependencies=""/>
    <InitialUnknown valueReference="114" dependencies=""/>
    <InitialUnknown valueReference="115" dependencies=""/>
    <InitialUnknown valueReference="116" dependencies=""/>
    <InitialUnknown valueReference="117" dependencies=""/>
    <InitialUnknown valueReference="118" dependencies=""/>
    <InitialUnknown valueReference="119" dependencies=""/>
    <InitialUnknown valueReference="120" dependencies=""/>
    <InitialUnknown valueReference="121" dependencies=""/>
    <InitialUnknown valueReference="122" dependencies=""/>
    <InitialUnknown valueReference="123" dependencies=""/>
    <InitialUnknown valueReference="124" dependencies=""/>
    <InitialUnknown valueReference="125" dependencies=""/>
    <InitialUnknown valueReference="126" dependencies=""/>
    <InitialUnknown valueReference="127" dependencies=""/>
    <InitialUnknown valueReference="128" dependencies=""/>
    <InitialUnknown valueReference="129" dependencies=""/>
    <InitialUnknown valueReference="130" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
