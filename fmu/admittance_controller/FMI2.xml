<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="AdmittanceController" guid="{e249e7b4-b464-bcb8-e235-071dd56f78df}" description="Complemented admittance controller of the 3UPS+RPU knee rehabilitation robot: admittance model, Type II singularity avoidance (Algorithms 1 and 2), PD+G and drive volts; one control cycle per t_s" author="knee-rehab project" version="0.1.0" license="MIT OR Apache-2.0" generationTool="knee-rehab model_description 0.1.0" generationDateAndTime="2026-12-13T00:00:00Z" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="AdmittanceController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/V">
      <BaseUnit m="-1" s="1" A="1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="deg">
      <BaseUnit rad="1" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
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
  <DefaultExperiment startTime="0.0" stopTime="60.0" stepSize="0.01"/>
  <ModelVariables>
    <!-- Index 1 -->
    <ScalarVariable name="x_r" valueReference="1" description="Reference pose X_r: x" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 2 -->
    <ScalarVariable name="z_r" valueReference="2" description="Reference pose X_r: z" causality="input" variability="continuous">
      <Real unit="m" start="0.75"/>
    </ScalarVariable>
    <!-- Index 3 -->
    <ScalarVariable name="theta_r" valueReference="3" description="Reference pose X_r: theta" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- Index 4 -->
    <ScalarVariable name="psi_r" valueReference="4" description="Reference pose X_r: psi (internal-external rotation)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- Index 5 -->
    <ScalarVariable name="Fx_r" valueReference="5" description="Reference wrench F_r: Fx" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- Index 6 -->
    <ScalarVariable name="Fz_r" valueReference="6" description="Reference wrench F_r: Fz" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- Index 7 -->
    <ScalarVariable name="My_r" valueReference="7" description="Reference wrench F_r: My" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 8 -->
    <ScalarVariable name="Mz_r" valueReference="8" description="Reference wrench F_r: Mz" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 9 -->
    <ScalarVariable name="Fx_c" valueReference="9" description="Measured wrench F_c (F/T sensor, platform on limb): Fx" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- Index 10 -->
    <ScalarVariable name="Fz_c" valueReference="10" description="Measured wrench F_c: Fz" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- Index 11 -->
    <ScalarVariable name="My_c" valueReference="11" description="Measured wrench F_c: My" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 12 -->
    <ScalarVariable name="Mz_c" valueReference="12" description="Measured wrench F_c: Mz" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 13 -->
    <ScalarVariable name="x_c" valueReference="13" description="Measured pose X_c (motion capture): x" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 14 -->
    <ScalarVariable name="z_c" valueReference="14" description="Measured pose X_c: z" causality="input" variability="continuous">
      <Real unit="m" start="0.75"/>
    </ScalarVariable>
    <!-- Index 15 -->
    <ScalarVariable name="theta_c" valueReference="15" description="Measured pose X_c: theta" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- Index 16 -->
    <ScalarVariable name="psi_c" valueReference="16" description="Measured pose X_c: psi" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- Index 17 -->
    <ScalarVariable name="q1_c" valueReference="17" description="Measured length of actuator 1 (q13, encoder)" causality="input" variability="continuous">
      <Real unit="m" start="0.7566372975210778"/>
    </ScalarVariable>
    <!-- Index 18 -->
    <ScalarVariable name="q2_c" valueReference="18" description="Measured length of actuator 2 (q23, encoder)" causality="input" variability="continuous">
      <Real unit="m" start="0.8011153528619435"/>
    </ScalarVariable>
    <!-- Index 19 -->
    <ScalarVariable name="q3_c" valueReference="19" description="Measured length of actuator 3 (q33, encoder)" causality="input" variability="continuous">
      <Real unit="m" start="0.7952986860293434"/>
    </ScalarVariable>
    <!-- Index 20 -->
    <ScalarVariable name="q4_c" valueReference="20" description="Measured length of actuator 4 (q42, encoder)" causality="input" variability="continuous">
      <Real unit="m" start="0.75"/>
    </ScalarVariable>
    <!-- Index 21 -->
    <ScalarVariable name="ft_tare" valueReference="21" description="Tare: on a rising edge the cycle captures the offset that makes its conditioned wrench zero" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- Index 22 -->
    <ScalarVariable name="x_a" valueReference="101" description="Admittance-adapted pose X_a = X_r + DeltaX: x" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 23 -->
    <ScalarVariable name="z_a" valueReference="102" description="Admittance-adapted pose X_a: z" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 24 -->
    <ScalarVariable name="theta_a" valueReference="103" description="Admittance-adapted pose X_a: theta" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- Index 25 -->
    <ScalarVariable name="psi_a" valueReference="104" description="Admittance-adapted pose X_a: psi" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- Index 26 -->
    <ScalarVariable name="q1_a" valueReference="105" description="Inverse kinematics of X_a: actuator 1" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 27 -->
    <ScalarVariable name="q2_a" valueReference="106" description="Inverse kinematics of X_a: actuator 2" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 28 -->
    <ScalarVariable name="q3_a" valueReference="107" description="Inverse kinematics of X_a: actuator 3" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 29 -->
    <ScalarVariable name="q4_a" valueReference="108" description="Inverse kinematics of X_a: actuator 4" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 30 -->
    <ScalarVariable name="q1_d" valueReference="109" description="Singularity-free joint reference q_ind_d: actuator 1" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 31 -->
    <ScalarVariable name="q2_d" valueReference="110" description="Singularity-free joint reference q_ind_d: actuator 2" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 32 -->
    <ScalarVariable name="q3_d" valueReference="111" description="Singularity-free joint reference q_ind_d: actuator 3" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 33 -->
    <ScalarVariable name="q4_d" valueReference="112" description="Singularity-free joint reference q_ind_d: actuator 4" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- Index 34 -->
    <ScalarVariable name="tau1" valueReference="113" description="PD+G actuator force command, actuator 1" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- Index 35 -->
    <ScalarVariable name="tau2" valueReference="114" description="PD+G actuator force command, actuator 2" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- Index 36 -->
    <ScalarVariable name="tau3" valueReference="115" description="PD+G actuator force command, actuator 3" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- Index 37 -->
    <ScalarVariable name="tau4" valueReference="116" description="PD+G actuator force command, actuator 4" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- Index 38 -->
    <ScalarVariable name="u1" valueReference="117" description="Drive voltage of actuator 1 (tau1 / forcePerVolt1, saturated)" causality="output" variability="discrete" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- Index 39 -->
    <ScalarVariable name="u2" valueReference="118" description="Drive voltage of actuator 2, saturated" causality="output" variability="discrete" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- Index 40 -->
    <ScalarVariable name="u3" valueReference="119" description="Drive voltage of actuator 3, saturated" causality="output" variability="discrete" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- Index 41 -->
    <ScalarVariable name="u4" valueReference="120" description="Drive voltage of actuator 4, saturated" causality="output" variability="discrete" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- Index 42 -->
    <ScalarVariable name="minOmega_a" valueReference="121" description="Minimum Omega_ij of X_a" causality="output" variability="discrete" initial="calculated">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- Index 43 -->
    <ScalarVariable name="minOmega_c" valueReference="122" description="Minimum Omega_ij of X_c" causality="output" variability="discrete" initial="calculated">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- Index 44 -->
    <ScalarVariable name="Omega_12_c" valueReference="123" description="Omega_12 of X_c" causality="output" variability="discrete" initial="calculated">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- Index 45 -->
    <ScalarVariable name="Omega_13_c" valueReference="124" description="Omega_13 of X_c" causality="output" variability="discrete" initial="calculated">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- Index 46 -->
    <ScalarVariable name="Omega_14_c" valueReference="125" description="Omega_14 of X_c" causality="output" variability="discrete" initial="calculated">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- Index 47 -->
    <ScalarVariable name="Omega_23_c" valueReference="126" description="Omega_23 of X_c" causality="output" variability="discrete" initial="calculated">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- Index 48 -->
    <ScalarVariable name="Omega_24_c" valueReference="127" description="Omega_24 of X_c" causality="output" variability="discrete" initial="calculated">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- Index 49 -->
    <ScalarVariable name="Omega_34_c" valueReference="128" description="Omega_34 of X_c" causality="output" variability="discrete" initial="calculated">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- Index 50 -->
    <ScalarVariable name="minPair_c" valueReference="129" description="Row of M_pa (1..6) behind minOmega_c; 0 before a valid X_c" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- Index 51 -->
    <ScalarVariable name="ext_pin" valueReference="130" description="Admittance enabled (true) or gated off by the avoidance" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- Index 52 -->
    <ScalarVariable name="dIota1" valueReference="131" description="Integer deviation vector: actuator 1" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- Index 53 -->
    <ScalarVariable name="dIota2" valueReference="132" description="Integer deviation vector: actuator 2" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- Index 54 -->
    <ScalarVariable name="dIota3" valueReference="133" description="Integer deviation vector: actuator 3" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- Index 55 -->
    <ScalarVariable name="dIota4" valueReference="134" description="Integer deviation vector: actuator 4" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- Index 56 -->
    <ScalarVariable name="tau_g1" valueReference="135" description="Gravity-compensation force used in tau1" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- Index 57 -->
    <ScalarVariable name="tau_g2" valueReference="136" description="Gravity-compensation force used in tau2" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- Index 58 -->
    <ScalarVariable name="tau_g3" valueReference="137" description="Gravity-compensation force used in tau3" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- Index 59 -->
    <ScalarVariable name="tau_g4" valueReference="138" description="Gravity-compensation force used in tau4" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- Index 60 -->
    <ScalarVariable name="minPair_a" valueReference="139" description="Row of M_pa (1..6) behind minOmega_a" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- Index 61 -->
    <ScalarVariable name="u_saturated" valueReference="140" description="At least one drive voltage was clipped to +-u_max this cycle" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- Index 62 -->
    <ScalarVariable name="cycles" valueReference="141" description="Number of the control cycle the outputs come from (1: the cycle at the start time, shown from initialization on)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- Index 63 -->
    <ScalarVariable name="Fx_cond" valueReference="142" description="Measured wrench after the conditioning (filter, bias, tare, end-effector weight), before the dead zone" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- Index 64 -->
    <ScalarVariable name="Fz_cond" valueReference="143" description="Measured wrench after the conditioning (filter, bias, tare, end-effector weight), before the dead zone" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- Index 65 -->
    <ScalarVariable name="My_cond" valueReference="144" description="Measured wrench after the conditioning (filter, bias, tare, end-effector weight), before the dead zone" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- Index 66 -->
    <ScalarVariable name="Mz_cond" valueReference="145" description="Measured wrench after the conditioning (filter, bias, tare, end-effector weight), before the dead zone" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- Index 67 -->
    <ScalarVariable name="wrench_saturated" valueReference="146" description="The conditioned wrench is beyond wrench_limit_force or wrench_limit_moment: the admittance holds instead of integrating" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- Index 68 -->
    <ScalarVariable name="R1" valueReference="201" description="Geometry (RParam): base joint of limb 1 at A0 = (-R1, 0, 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.3"/>
    </ScalarVariable>
    <!-- Index 69 -->
    <ScalarVariable name="R2" valueReference="202" description="Geometry (RParam): radius of base joint B0 of limb 2 (angle beta_FD)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.3"/>
    </ScalarVariable>
    <!-- Index 70 -->
    <ScalarVariable name="R3" valueReference="203" description="Geometry (RParam): radius of base joint C0 of limb 3 (angle beta_FI)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.3"/>
    </ScalarVariable>
    <!-- Index 71 -->
    <ScalarVariable name="d_s" valueReference="204" description="Geometry (RParam): base joint of the central limb at D0 = (d_s, 0, 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 72 -->
    <ScalarVariable name="beta_FD" valueReference="205" description="Geometry (RParam): angle of base joint B0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.08726646259971647"/>
    </ScalarVariable>
    <!-- Index 73 -->
    <ScalarVariable name="beta_FI" valueReference="206" description="Geometry (RParam): angle of base joint C0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="1.5707963267948966"/>
    </ScalarVariable>
    <!-- Index 74 -->
    <ScalarVariable name="Rm1" valueReference="207" description="Geometry (RParam): platform joint of limb 1 at A1 = (-Rm1, 0, 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- Index 75 -->
    <ScalarVariable name="Rm2" valueReference="208" description="Geometry (RParam): radius of platform joint B1 of limb 2 (angle beta_MD)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- Index 76 -->
    <ScalarVariable name="Rm3" valueReference="209" description="Geometry (RParam): radius of platform joint C1 of limb 3 (angle beta_MI)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- Index 77 -->
    <ScalarVariable name="beta_MD" valueReference="210" description="Geometry (RParam): angle of platform joint B1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="1.2217304763960306"/>
    </ScalarVariable>
    <!-- Index 78 -->
    <ScalarVariable name="beta_MI" valueReference="211" description="Geometry (RParam): angle of platform joint C1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.5235987755982988"/>
    </ScalarVariable>
    <!-- Index 79 -->
    <ScalarVariable name="q_min1" valueReference="212" description="Joint limit: minimum length of actuator 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.6537"/>
    </ScalarVariable>
    <!-- Index 80 -->
    <ScalarVariable name="q_min2" valueReference="213" description="Joint limit: minimum length of actuator 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.6474"/>
    </ScalarVariable>
    <!-- Index 81 -->
    <ScalarVariable name="q_min3" valueReference="214" description="Joint limit: minimum length of actuator 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.6502"/>
    </ScalarVariable>
    <!-- Index 82 -->
    <ScalarVariable name="q_min4" valueReference="215" description="Joint limit: minimum length of actuator 4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.549"/>
    </ScalarVariable>
    <!-- Index 83 -->
    <ScalarVariable name="q_max1" valueReference="216" description="Joint limit: maximum length of actuator 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.9337"/>
    </ScalarVariable>
    <!-- Index 84 -->
    <ScalarVariable name="q_max2" valueReference="217" description="Joint limit: maximum length of actuator 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.9274"/>
    </ScalarVariable>
    <!-- Index 85 -->
    <ScalarVariable name="q_max3" valueReference="218" description="Joint limit: maximum length of actuator 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.9302"/>
    </ScalarVariable>
    <!-- Index 86 -->
    <ScalarVariable name="q_max4" valueReference="219" description="Joint limit: maximum length of actuator 4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.8290000000000001"/>
    </ScalarVariable>
    <!-- Index 87 -->
    <ScalarVariable name="spherical_max" valueReference="220" description="Spherical-joint limit: largest angle between a limb and the platform normal" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.0" start="0.6632251157578453"/>
    </ScalarVariable>
    <!-- Index 88 -->
    <ScalarVariable name="universal_max" valueReference="221" description="Central universal-joint limit: largest |theta + q41|" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.0" start="1.5707963267948966"/>
    </ScalarVariable>
    <!-- Index 89 -->
    <ScalarVariable name="t_s" valueReference="222" description="Controller sample time: one control cycle per t_s of simulated time (Table A.1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-6" max="1.0" start="0.01"/>
    </ScalarVariable>
    <!-- Index 90 -->
    <ScalarVariable name="avoidance" valueReference="301" description="false runs the conventional admittance controller (q_d = q_a, ext_pin = true)" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- Index 91 -->
    <ScalarVariable name="m_x" valueReference="302" description="Admittance model mass, x (Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="kg" min="0.0" start="200.0"/>
    </ScalarVariable>
    <!-- Index 92 -->
    <ScalarVariable name="m_z" valueReference="303" description="Admittance model mass, z (Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="kg" min="0.0" start="200.0"/>
    </ScalarVariable>
    <!-- Index 93 -->
    <ScalarVariable name="m_theta" valueReference="304" description="Admittance model inertia, theta (Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="kg.m2" min="0.0" start="20.0"/>
    </ScalarVariable>
    <!-- Index 94 -->
    <ScalarVariable name="m_psi" valueReference="305" description="Admittance model inertia, psi (Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="kg.m2" min="0.0" start="20.0"/>
    </ScalarVariable>
    <!-- Index 95 -->
    <ScalarVariable name="c_x" valueReference="306" description="Admittance model damping, x (Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.s/m" min="0.0" start="894.0"/>
    </ScalarVariable>
    <!-- Index 96 -->
    <ScalarVariable name="c_z" valueReference="307" description="Admittance model damping, z (Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.s/m" min="0.0" start="894.0"/>
    </ScalarVariable>
    <!-- Index 97 -->
    <ScalarVariable name="c_theta" valueReference="308" description="Admittance model damping, theta (Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="89.4"/>
    </ScalarVariable>
    <!-- Index 98 -->
    <ScalarVariable name="c_psi" valueReference="309" description="Admittance model damping, psi (Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" start="89.4"/>
    </ScalarVariable>
    <!-- Index 99 -->
    <ScalarVariable name="k_x" valueReference="310" description="Admittance model stiffness, x (Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N/m" min="0.0" start="250.0"/>
    </ScalarVariable>
    <!-- Index 100 -->
    <ScalarVariable name="k_z" valueReference="311" description="Admittance model stiffness, z (Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N/m" min="0.0" start="500.0"/>
    </ScalarVariable>
    <!-- Index 101 -->
    <ScalarVariable name="k_theta" valueReference="312" description="Admittance model stiffness, theta (Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- Index 102 -->
    <ScalarVariable name="k_psi" valueReference="313" description="Admittance model stiffness, psi (Table 1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m/rad" min="0.0" start="25.0"/>
    </ScalarVariable>
    <!-- Index 103 -->
    <ScalarVariable name="v_d" valueReference="314" description="Avoidance velocity per actuator (Table A.1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="m/s" min="0.0" start="0.01"/>
    </ScalarVariable>
    <!-- Index 104 -->
    <ScalarVariable name="Omega_lim" valueReference="315" description="Singularity threshold on Omega_ij (Table A.1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="deg" min="0.0" max="90.0" start="2.0"/>
    </ScalarVariable>
    <!-- Index 105 -->
    <ScalarVariable name="Kp1" valueReference="316" description="Proportional gain of the PD+G loop, actuator 1" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N/m" min="0.0" start="27394.2"/>
    </ScalarVariable>
    <!-- Index 106 -->
    <ScalarVariable name="Kp2" valueReference="317" description="Proportional gain of the PD+G loop, actuator 2" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N/m" min="0.0" start="27394.2"/>
    </ScalarVariable>
    <!-- Index 107 -->
    <ScalarVariable name="Kp3" valueReference="318" description="Proportional gain of the PD+G loop, actuator 3" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N/m" min="0.0" start="27394.2"/>
    </ScalarVariable>
    <!-- Index 108 -->
    <ScalarVariable name="Kp4" valueReference="319" description="Proportional gain of the PD+G loop, actuator 4" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N/m" min="0.0" start="255168.2"/>
    </ScalarVariable>
    <!-- Index 109 -->
    <ScalarVariable name="Kd1" valueReference="320" description="Derivative gain of the PD+G loop, actuator 1" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.s/m" min="0.0" start="109.75"/>
    </ScalarVariable>
    <!-- Index 110 -->
    <ScalarVariable name="Kd2" valueReference="321" description="Derivative gain of the PD+G loop, actuator 2" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.s/m" min="0.0" start="109.75"/>
    </ScalarVariable>
    <!-- Index 111 -->
    <ScalarVariable name="Kd3" valueReference="322" description="Derivative gain of the PD+G loop, actuator 3" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.s/m" min="0.0" start="109.75"/>
    </ScalarVariable>
    <!-- Index 112 -->
    <ScalarVariable name="Kd4" valueReference="323" description="Derivative gain of the PD+G loop, actuator 4" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.s/m" min="0.0" start="17927.45"/>
    </ScalarVariable>
    <!-- Index 113 -->
    <ScalarVariable name="derivative_filter_time" valueReference="324" description="Time constant of the filter on the error derivative (0: backward difference)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" min="0.0" start="0.002"/>
    </ScalarVariable>
    <!-- Index 114 -->
    <ScalarVariable name="forcePerVolt1" valueReference="325" description="Drive constant of actuator 1: u1 = tau1 / forcePerVolt1" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N/V" min="0.0" start="28.4628"/>
    </ScalarVariable>
    <!-- Index 115 -->
    <ScalarVariable name="forcePerVolt2" valueReference="326" description="Drive constant of actuator 2" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N/V" min="0.0" start="28.4628"/>
    </ScalarVariable>
    <!-- Index 116 -->
    <ScalarVariable name="forcePerVolt3" valueReference="327" description="Drive constant of actuator 3" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N/V" min="0.0" start="28.4628"/>
    </ScalarVariable>
    <!-- Index 117 -->
    <ScalarVariable name="forcePerVolt4" valueReference="328" description="Drive constant of actuator 4" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N/V" min="0.0" start="246.6779"/>
    </ScalarVariable>
    <!-- Index 118 -->
    <ScalarVariable name="u_max" valueReference="329" description="Drive voltage saturation (symmetric)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="V" min="0.0" start="9.5"/>
    </ScalarVariable>
    <!-- Index 119 -->
    <ScalarVariable name="deadZone_Fx" valueReference="330" description="Dead zone half-width on Fx_c" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 120 -->
    <ScalarVariable name="deadZone_Fz" valueReference="331" description="Dead zone half-width on Fz_c" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 121 -->
    <ScalarVariable name="deadZone_My" valueReference="332" description="Dead zone half-width on My_c" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 122 -->
    <ScalarVariable name="deadZone_Mz" valueReference="333" description="Dead zone half-width on Mz_c" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 123 -->
    <ScalarVariable name="ext_pin_gate_c" valueReference="334" description="Not in the paper (default false): also gate the admittance while minOmega_c &lt;= Omega_lim" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- Index 124 -->
    <ScalarVariable name="wrench_cutoff_Fx" valueReference="335" description="Cutoff (Hz) of the first-order low-pass on this component of F_c; 0: no filter" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 125 -->
    <ScalarVariable name="wrench_cutoff_Fz" valueReference="336" description="Cutoff (Hz) of the first-order low-pass on this component of F_c; 0: no filter" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 126 -->
    <ScalarVariable name="wrench_cutoff_My" valueReference="337" description="Cutoff (Hz) of the first-order low-pass on this component of F_c; 0: no filter" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 127 -->
    <ScalarVariable name="wrench_cutoff_Mz" valueReference="338" description="Cutoff (Hz) of the first-order low-pass on this component of F_c; 0: no filter" causality="parameter" variability="tunable" initial="exact">
      <Real unit="1/s" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 128 -->
    <ScalarVariable name="ft_bias_Fx" valueReference="339" description="Bias subtracted from this component of F_c (before the tare offset)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- Index 129 -->
    <ScalarVariable name="ft_bias_Fz" valueReference="340" description="Bias subtracted from this component of F_c (before the tare offset)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- Index 130 -->
    <ScalarVariable name="ft_bias_My" valueReference="341" description="Bias subtracted from this component of F_c (before the tare offset)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 131 -->
    <ScalarVariable name="ft_bias_Mz" valueReference="342" description="Bias subtracted from this component of F_c (before the tare offset)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- Index 132 -->
    <ScalarVariable name="ee_mass" valueReference="343" description="Mass of the end effector after the F/T sensor (foot plate), removed from F_c at the measured pose; 0: none" causality="parameter" variability="tunable" initial="exact">
      <Real unit="kg" min="0.0" max="50.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 133 -->
    <ScalarVariable name="ee_com_x" valueReference="344" description="End effector after the F/T sensor: centre of mass in the sensor frame" causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" min="-2.0" max="2.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 134 -->
    <ScalarVariable name="ee_com_y" valueReference="345" description="End effector after the F/T sensor: centre of mass in the sensor frame" causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" min="-2.0" max="2.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 135 -->
    <ScalarVariable name="ee_com_z" valueReference="346" description="End effector after the F/T sensor: centre of mass in the sensor frame" causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" min="-2.0" max="2.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 136 -->
    <ScalarVariable name="ft_origin_x" valueReference="347" description="Origin of the F/T sensor frame in the platform (mobile) frame" causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" min="-2.0" max="2.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 137 -->
    <ScalarVariable name="ft_origin_y" valueReference="348" description="Origin of the F/T sensor frame in the platform (mobile) frame" causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" min="-2.0" max="2.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 138 -->
    <ScalarVariable name="ft_origin_z" valueReference="349" description="Origin of the F/T sensor frame in the platform (mobile) frame" causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" min="-2.0" max="2.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 139 -->
    <ScalarVariable name="ft_roll" valueReference="350" description="Orientation of the F/T sensor frame on the platform: R_s = Rz(yaw) Ry(pitch) Rx(roll)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- Index 140 -->
    <ScalarVariable name="ft_pitch" valueReference="351" description="Orientation of the F/T sensor frame on the platform: R_s = Rz(yaw) Ry(pitch) Rx(roll)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- Index 141 -->
    <ScalarVariable name="ft_yaw" valueReference="352" description="Orientation of the F/T sensor frame on the platform: R_s = Rz(yaw) Ry(pitch) Rx(roll)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- Index 142 -->
    <ScalarVariable name="wrench_limit_force" valueReference="353" description="Admittance saturation: beyond this |(Fx, Fz)| of the conditioned wrench the admittance holds; 0: no limit" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 143 -->
    <ScalarVariable name="wrench_limit_moment" valueReference="354" description="Admittance saturation: beyond this |(My, Mz)| of the conditioned wrench the admittance holds; 0: no limit" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- Index 144 -->
    <ScalarVariable name="selected_x" valueReference="355" description="Admittance acts on this axis; false: e_F = 0 on it, so at rest X_a = X_r there" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- Index 145 -->
    <ScalarVariable name="selected_z" valueReference="356" description="Admittance acts on this axis; false: e_F = 0 on it, so at rest X_a = X_r there" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- Index 146 -->
    <ScalarVariable name="selected_theta" valueReference="357" description="Admittance acts on this axis; false: e_F = 0 on it, so at rest X_a = X_r there" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- Index 147 -->
    <ScalarVariable name="selected_psi" valueReference="358" description="Admittance acts on this axis; false: e_F = 0 on it, so at rest X_a = X_r there" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- Index 148 -->
    <ScalarVariable name="anti_chatter" valueReference="359" description="Not in the paper (default 0, the published Algorithm 1): 1 hysteresis (return only while minOmega_a and minOmega_c &gt; Omega_lim + anti_chatter_band), 2 dwell (return only anti_chatter_dwell cycles after the last avoiding move)" causality="parameter" variability="tunable" initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- Index 149 -->
    <ScalarVariable name="anti_chatter_band" valueReference="360" description="Hysteresis band above Omega_lim of anti_chatter = 1" causality="parameter" variability="tunable" initial="exact">
      <Real unit="deg" min="0.0" max="45.0" start="0.5"/>
    </ScalarVariable>
    <!-- Index 150 -->
    <ScalarVariable name="anti_chatter_dwell" valueReference="361" description="Dwell (cycles, 1..60000) of anti_chatter = 2" causality="parameter" variability="tunable" initial="exact">
      <Integer start="50"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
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
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="22" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="25" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="30" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="31" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="32" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="33" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="34" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="35" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="39" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="41" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="42" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="43" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="44" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="45" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="46" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="47" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="48" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="49" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="50" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="51" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="52" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="53" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="54" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="55" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="56" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="57" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="58" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="59" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="60" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="61" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="62" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="63" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="64" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="65" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="66" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="67" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
