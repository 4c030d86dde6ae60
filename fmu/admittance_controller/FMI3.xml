<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="AdmittanceController" instantiationToken="{e249e7b4-b464-bcb8-e235-071dd56f78df}" description="Complemented admittance controller of the 3UPS+RPU knee rehabilitation robot: admittance model, Type II singularity avoidance (Algorithms 1 and 2), PD+G and drive volts; one control cycle per t_s" author="knee-rehab project" version="0.1.0" license="MIT OR Apache-2.0" generationTool="knee-rehab model_description 0.1.0" generationDateAndTime="2026-12-13T00:00:00Z" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="AdmittanceController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="x_r" valueReference="1" description="Reference pose X_r: x" causality="input" variability="continuous" unit="m" start="0.0"/>
    <Float64 name="z_r" valueReference="2" description="Reference pose X_r: z" causality="input" variability="continuous" unit="m" start="0.75"/>
    <Float64 name="theta_r" valueReference="3" description="Reference pose X_r: theta" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0.0"/>
    <Float64 name="psi_r" valueReference="4" description="Reference pose X_r: psi (internal-external rotation)" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0.0"/>
    <Float64 name="Fx_r" valueReference="5" description="Reference wrench F_r: Fx" causality="input" variability="continuous" unit="N" start="0.0"/>
    <Float64 name="Fz_r" valueReference="6" description="Reference wrench F_r: Fz" causality="input" variability="continuous" unit="N" start="0.0"/>
    <Float64 name="My_r" valueReference="7" description="Reference wrench F_r: My" causality="input" variability="continuous" unit="N.m" start="0.0"/>
    <Float64 name="Mz_r" valueReference="8" description="Reference wrench F_r: Mz" causality="input" variability="continuous" unit="N.m" start="0.0"/>
    <Float64 name="Fx_c" valueReference="9" description="Measured wrench F_c (F/T sensor, platform on limb): Fx" causality="input" variability="continuous" unit="N" start="0.0"/>
    <Float64 name="Fz_c" valueReference="10" description="Measured wrench F_c: Fz" causality="input" variability="continuous" unit="N" start="0.0"/>
    <Float64 name="My_c" valueReference="11" description="Measured wrench F_c: My" causality="input" variability="continuous" unit="N.m" start="0.0"/>
    <Float64 name="Mz_c" valueReference="12" description="Measured wrench F_c: Mz" causality="input" variability="continuous" unit="N.m" start="0.0"/>
    <Float64 name="x_c" valueReference="13" description="Measured pose X_c (motion capture): x" causality="input" variability="continuous" unit="m" start="0.0"/>
    <Float64 name="z_c" valueReference="14" description="Measured pose X_c: z" causality="input" variability="continuous" unit="m" start="0.75"/>
    <Float64 name="theta_c" valueReference="15" description="Measured pose X_c: theta" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0.0"/>
    <Float64 name="psi_c" valueReference="16" description="Measured pose X_c: psi" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0.0"/>
    <Float64 name="q1_c" valueReference="17" description="Measured length of actuator 1 (q13, encoder)" causality="input" variability="continuous" unit="m" start="0.7566372975210778"/>
    <Float64 name="q2_c" valueReference="18" description="Measured length of actuator 2 (q23, encoder)" causality="input" variability="continuous" unit="m" start="0.8011153528619435"/>
    <Float64 name="q3_c" valueReference="19" description="Measured length of actuator 3 (q33, encoder)" causality="input" variability="continuous" unit="m" start="0.7952986860293434"/>
    <Float64 name="q4_c" valueReference="20" description="Measured length of actuator 4 (q42, encoder)" causality="input" variability="continuous" unit="m" start="0.75"/>
    <Boolean name="ft_tare" valueReference="21" description="Tare: on a rising edge the cycle captures the offset that makes its conditioned wrench zero" causality="input" variability="discrete" start="false"/>
    <Float64 name="x_a" valueReference="101" description="Admittance-adapted pose X_a = X_r + DeltaX: x" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="z_a" valueReference="102" description="Admittance-adapted pose X_a: z" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="theta_a" valueReference="103" description="Admittance-adapted pose X_a: theta" causality="output" variability="discrete" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="psi_a" valueReference="104" description="Admittance-adapted pose X_a: psi" causality="output" variability="discrete" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="q1_a" valueReference="105" description="Inverse kinematics of X_a: actuator 1" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="q2_a" valueReference="106" description="Inverse kinematics of X_a: actuator 2" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="q3_a" valueReference="107" description="Inverse kinematics of X_a: actuator 3" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="q4_a" valueReference="108" description="Inverse kinematics of X_a: actuator 4" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="q1_d" valueReference="109" description="Singularity-free joint reference q_ind_d: actuator 1" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="q2_d" valueReference="110" description="Singularity-free joint reference q_ind_d: actuator 2" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="q3_d" valueReference="111" description="Singularity-free joint reference q_ind_d: actuator 3" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="q4_d" valueReference="112" description="Singularity-free joint reference q_ind_d: actuator 4" causality="output" variability="discrete" initial="calculated" unit="m"/>
    <Float64 name="tau1" valueReference="113" description="PD+G actuator force command, actuator 1" causality="output" variability="discrete" initial="calculated" unit="N"/>
    <Float64 name="tau2" valueReference="114" description="PD+G actuator force command, actuator 2" causality="output" variability="discrete" initial="calculated" unit="N"/>
    <Float64 name="tau3" valueReference="115" description="PD+G actuator force command, actuator 3" causality="output" variability="discrete" initial="calculated" unit="N"/>
    <Float64 name="tau4" valueReference="116" description="PD+G actuator force command, actuator 4" causality="output" variability="discrete" initial="calculated" unit="N"/>
    <Float64 name="u1" valueReference="117" description="Drive voltage of actuator 1 (tau1 / forcePerVolt1, saturated)" causality="output" variability="discrete" initial="calculated" unit="V"/>
    <Float64 name="u2" valueReference="118" description="Drive voltage of actuator 2, saturated" causality="output" variability="discrete" initial="calculated" unit="V"/>
    <Float64 name="u3" valueReference="119" description="Drive voltage of actuator 3, saturated" causality="output" variability="discrete" initial="calculated" unit="V"/>
    <Float64 name="u4" valueReference="120" description="Drive voltage of actuator 4, saturated" causality="output" variability="discrete" initial="calculated" unit="V"/>
    <Float64 name="minOmega_a" valueReference="121" description="Minimum Omega_ij of X_a" causality="output" variability="discrete" initial="calculated" unit="deg"/>
    <Float64 name="minOmega_c" valueReference="122" description="Minimum Omega_ij of X_c" causality="output" variability="discrete" initial="calculated" unit="deg"/>
    <Float64 name="Omega_12_c" valueReference="123" description="Omega_12 of X_c" causality="output" variability="discrete" initial="calculated" unit="deg"/>
    <Float64 name="Omega_13_c" valueReference="124" description="Omega_13 of X_c" causality="output" variability="discrete" initial="calculated" unit="deg"/>
    <Float64 name="Omega_14_c" valueReference="125" description="Omega_14 of X_c" causality="output" variability="discrete" initial="calculated" unit="deg"/>
    <Float64 name="Omega_23_c" valueReference="126" description="Omega_23 of X_c" causality="output" variability="discrete" initial="calculated" unit="deg"/>
    <Float64 name="Omega_24_c" valueReference="127" description="Omega_24 of X_c" causality="output" variability="discrete" initial="calculated" unit="deg"/>
    <Float64 name="Omega_34_c" valueReference="128" description="Omega_34 of X_c" causality="output" variability="discrete" initial="calculated" unit="deg"/>
    <Int32 name="minPair_c" valueReference="129" description="Row of M_pa (1..6) behind minOmega_c; 0 before a valid X_c" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="ext_pin" valueReference="130" description="Admittance enabled (true) or gated off by the avoidance" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="dIota1" valueReference="131" description="Integer deviation vector: actuator 1" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="dIota2" valueReference="132" description="Integer deviation vector: actuator 2" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="dIota3" valueReference="133" description="Integer deviation vector: actuator 3" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="dIota4" valueReference="134" description="Integer deviation vector: actuator 4" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="tau_g1" valueReference="135" description="Gravity-compensation force used in tau1" causality="output" variability="discrete" initial="calculated" unit="N"/>
    <Float64 name="tau_g2" valueReference="136" description="Gravity-compensation force used in tau2" causality="output" variability="discrete" initial="calculated" unit="N"/>
    <Float64 name="tau_g3" valueReference="137" description="Gravity-compensation force used in tau3" causality="output" variability="discrete" initial="calculated" unit="N"/>
    <Float64 name="tau_g4" valueReference="138" description="Gravity-compensation force used in tau4" causality="output" variability="discrete" initial="calculated" unit="N"/>
    <Int32 name="minPair_a" valueReference="139" description="Row of M_pa (1..6) behind minOmega_a" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="u_saturated" valueReference="140" description="At least one drive voltage was clipped to +-u_max this cycle" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="cycles" valueReference="141" description="Number of the control cycle the outputs come from (1: the cycle at the start time, shown from initialization on)" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="Fx_cond" valueReference="142" description="Measured wrench after the conditioning (filter, bias, tare, end-effector weight), before the dead zone" causality="output" variability="discrete" initial="calculated" unit="N"/>
    <Float64 name="Fz_cond" valueReference="143" description="Measured wrench after the conditioning (filter, bias, tare, end-effector weight), before the dead zone" causality="output" variability="discrete" initial="calculated" unit="N"/>
    <Float64 name="My_cond" valueReference="144" description="Measured wrench after the conditioning (filter, bias, tare, end-effector weight), before the dead zone" causality="output" variability="discrete" initial="calculated" unit="N.m"/>
    <Float64 name="Mz_cond" valueReference="145" description="Measured wrench after the conditioning (filter, bias, tare, end-effector weight), before the dead zone" causality="output" variability="discrete" initial="calculated" unit="N.m"/>
    <Boolean name="wrench_saturated" valueReference="146" description="The conditioned wrench is beyond wrench_limit_force or wrench_limit_moment: the admittance holds instead of integrating" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="R1" valueReference="201" description="Geometry (RParam): base joint of limb 1 at A0 = (-R1, 0, 0)" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.3"/>
    <Float64 name="R2" valueReference="202" description="Geometry (RParam): radius of base joint B0 of limb 2 (angle beta_FD)" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.3"/>
    <Float64 name="R3" valueReference="203" description="Geometry (RParam): radius of base joint C0 of limb 3 (angle beta_FI)" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.3"/>
    <Float64 name="d_s" valueReference="204" description="Geometry (RParam): base joint of the central limb at D0 = (d_s, 0, 0)" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.0"/>
    <Float64 name="beta_FD" valueReference="205" description="Geometry (RParam): angle of base joint B0" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0.08726646259971647"/>
    <Float64 name="beta_FI" valueReference="206" description="Geometry (RParam): angle of base joint C0" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="1.5707963267948966"/>
    <Float64 name="Rm1" valueReference="207" description="Geometry (RParam): platform joint of limb 1 at A1 = (-Rm1, 0, 0)" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.2"/>
    <Float64 name="Rm2" valueReference="208" description="Geometry (RParam): radius of platform joint B1 of limb 2 (angle beta_MD)" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.2"/>
    <Float64 name="Rm3" valueReference="209" description="Geometry (RParam): radius of platform joint C1 of limb 3 (angle beta_MI)" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.2"/>
    <Float64 name="beta_MD" valueReference="210" description="Geometry (RParam): angle of platform joint B1" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="1.2217304763960306"/>
    <Float64 name="beta_MI" valueReference="211" description="Geometry (RParam): angle of platform joint C1" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0.5235987755982988"/>
    <Float64 name="q_min1" valueReference="212" description="Joint limit: minimum length of actuator 1" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.6537"/>
    <Float64 name="q_min2" valueReference="213" description="Joint limit: minimum length of actuator 2" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.6474"/>
    <Float64 name="q_min3" valueReference="214" description="Joint limit: minimum length of actuator 3" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.6502"/>
    <Float64 name="q_min4" valueReference="215" description="Joint limit: minimum length of actuator 4" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.549"/>
    <Float64 name="q_max1" valueReference="216" description="Joint limit: maximum length of actuator 1" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.9337"/>
    <Float64 name="q_max2" valueReference="217" description="Joint limit: maximum length of actuator 2" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.9274"/>
    <Float64 name="q_max3" valueReference="218" description="Joint limit: maximum length of actuator 3" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.9302"/>
    <Float64 name="q_max4" valueReference="219" description="Joint limit: maximum length of actuator 4" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.8290000000000001"/>
    <Float64 name="spherical_max" valueReference="220" description="Spherical-joint limit: largest angle between a limb and the platform normal" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="0.0" start="0.6632251157578453"/>
    <Float64 name="universal_max" valueReference="221" description="Central universal-joint limit: largest |theta + q41|" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" min="0.0" start="1.5707963267948966"/>
    <Float64 name="t_s" valueReference="222" description="Controller sample time: one control cycle per t_s of simulated time (Table A.1)" causality="parameter" variability="fixed" initial="exact" unit="s" min="1e-6" max="1.0" start="0.01"/>
    <Boolean name="avoidance" valueReference="301" description="false runs the conventional admittance controller (q_d = q_a, ext_pin = true)" causality="parameter" variability="tunable" initial="exact" start="true"/>
    <Float64 name="m_x" valueReference="302" description="Admittance model mass, x (Table 1)" causality="parameter" variability="tunable" initial="exact" unit="kg" min="0.0" start="200.0"/>
    <Float64 name="m_z" valueReference="303" description="Admittance model mass, z (Table 1)" causality="parameter" variability="tunable" initial="exact" unit="kg" min="0.0" start="200.0"/>
    <Float64 name="m_theta" valueReference="304" description="Admittance model inertia, theta (Table 1)" causality="parameter" variability="tunable" initial="exact" unit="kg.m2" min="0.0" start="20.0"/>
    <Float64 name="m_psi" valueReference="305" description="Admittance model inertia, psi (Table 1)" causality="parameter" variability="tunable" initial="exact" unit="kg.m2" min="0.0" start="20.0"/>
    <Float64 name="c_x" valueReference="306" description="Admittance model damping, x (Table 1)" causality="parameter" variability="tunable" initial="exact" unit="N.s/m" min="0.0" start="894.0"/>
    <Float64 name="c_z" valueReference="307" description="Admittance model damping, z (Table 1)" causality="parameter" variability="tunable" initial="exact" unit="N.s/m" min="0.0" start="894.0"/>
    <Float64 name="c_theta" valueReference="308" description="Admittance model damping, theta (Table 1)" causality="parameter" variability="tunable" initial="exact" unit="N.m.s/rad" min="0.0" start="89.4"/>
    <Float64 name="c_psi" valueReference="309" description="Admittance model damping, psi (Table 1)" causality="parameter" variability="tunable" initial="exact" unit="N.m.s/rad" min="0.0" start="89.4"/>
    <Float64 name="k_x" valueReference="310" description="Admittance model stiffness, x (Table 1)" causality="parameter" variability="tunable" initial="exact" unit="N/m" min="0.0" start="250.0"/>
    <Float64 name="k_z" valueReference="311" description="Admittance model stiffness, z (Table 1)" causality="parameter" variability="tunable" initial="exact" unit="N/m" min="0.0" start="500.0"/>
    <Float64 name="k_theta" valueReference="312" description="Admittance model stiffness, theta (Table 1)" causality="parameter" variability="tunable" initial="exact" unit="N.m/rad" min="0.0" start="25.0"/>
    <Float64 name="k_psi" valueReference="313" description="Admittance model stiffness, psi (Table 1)" causality="parameter" variability="tunable" initial="exact" unit="N.m/rad" min="0.0" start="25.0"/>
    <Float64 name="v_d" valueReference="314" description="Avoidance velocity per actuator (Table A.1)" causality="parameter" variability="tunable" initial="exact" unit="m/s" min="0.0" start="0.01"/>
    <Float64 name="Omega_lim" valueReference="315" description="Singularity threshold on Omega_ij (Table A.1)" causality="parameter" variability="tunable" initial="exact" unit="deg" min="0.0" max="90.0" start="2.0"/>
    <Float64 name="Kp1" valueReference="316" description="Proportional gain of the PD+G loop, actuator 1" causality="parameter" variability="tunable" initial="exact" unit="N/m" min="0.0" start="27394.2"/>
    <Float64 name="Kp2" valueReference="317" description="Proportional gain of the PD+G loop, actuator 2" causality="parameter" variability="tunable" initial="exact" unit="N/m" min="0.0" start="27394.2"/>
    <Float64 name="Kp3" valueReference="318" description="Proportional gain of the PD+G loop, actuator 3" causality="parameter" variability="tunable" initial="exact" unit="N/m" min="0.0" start="27394.2"/>
    <Float64 name="Kp4" valueReference="319" description="Proportional gain of the PD+G loop, actuator 4" causality="parameter" variability="tunable" initial="exact" unit="N/m" min="0.0" start="255168.2"/>
    <Float64 name="Kd1" valueReference="320" description="Derivative gain of the PD+G loop, actuator 1" causality="parameter" variability="tunable" initial="exact" unit="N.s/m" min="0.0" start="109.75"/>
    <Float64 name="Kd2" valueReference="321" description="Derivative gain of the PD+G loop, actuator 2" causality="parameter" variability="tunable" initial="exact" unit="N.s/m" min="0.0" start="109.75"/>
    <Float64 name="Kd3" valueReference="322" description="Derivative gain of the PD+G loop, actuator 3" causality="parameter" variability="tunable" initial="exact" unit="N.s/m" min="0.0" start="109.75"/>
    <Float64 name="Kd4" valueReference="323" description="Derivative gain of the PD+G loop, actuator 4" causality="parameter" variability="tunable" initial="exact" unit="N.s/m" min="0.0" start="17927.45"/>
    <Float64 name="derivative_filter_time" valueReference="324" description="Time constant of the filter on the error derivative (0: backward difference)" causality="parameter" variability="tunable" initial="exact" unit="s" min="0.0" start="0.002"/>
    <Float64 name="forcePerVolt1" valueReference="325" description="Drive constant of actuator 1: u1 = tau1 / forcePerVolt1" causality="parameter" variability="tunable" initial="exact" unit="N/V" min="0.0" start="28.4628"/>
    <Float64 name="forcePerVolt2" valueReference="326" description="Drive constant of actuator 2" causality="parameter" variability="tunable" initial="exact" unit="N/V" min="0.0" start="28.4628"/>
    <Float64 name="forcePerVolt3" valueReference="327" description="Drive constant of actuator 3" causality="parameter" variability="tunable" initial="exact" unit="N/V" min="0.0" start="28.4628"/>
    <Float64 name="forcePerVolt4" valueReference="328" description="Drive constant of actuator 4" causality="parameter" variability="tunable" initial="exact" unit="N/V" min="0.0" start="246.6779"/>
    <Float64 name="u_max" valueReference="329" description="Drive voltage saturation (symmetric)" causality="parameter" variability="tunable" initial="exact" unit="V" min="0.0" start="9.5"/>
    <Float64 name="deadZone_Fx" valueReference="330" description="Dead zone half-width on Fx_c" causality="parameter" variability="tunable" initial="exact" unit="N" min="0.0" start="0.0"/>
    <Float64 name="deadZone_Fz" valueReference="331" description="Dead zone half-width on Fz_c" causality="parameter" variability="tunable" initial="exact" unit="N" min="0.0" start="0.0"/>
    <Float64 name="deadZone_My" valueReference="332" description="Dead zone half-width on My_c" causality="parameter" variability="tunable" initial="exact" unit="N.m" min="0.0" start="0.0"/>
    <Float64 name="deadZone_Mz" valueReference="333" description="Dead zone half-width on Mz_c" causality="parameter" variability="tunable" initial="exact" unit="N.m" min="0.0" start="0.0"/>
    <Boolean name="ext_pin_gate_c" valueReference="334" description="Not in the paper (default false): also gate the admittance while minOmega_c &lt;= Omega_lim" causality="parameter" variability="tunable" initial="exact" start="false"/>
    <Float64 name="wrench_cutoff_Fx" valueReference="335" description="Cutoff (Hz) of the first-order low-pass on this component of F_c; 0: no filter" causality="parameter" variability="tunable" initial="exact" unit="1/s" min="0.0" start="0.0"/>
    <Float64 name="wrench_cutoff_Fz" valueReference="336" description="Cutoff (Hz) of the first-order low-pass on this component of F_c; 0: no filter" causality="parameter" variability="tunable" initial="exact" unit="1/s" min="0.0" start="0.0"/>
    <Float64 name="wrench_cutoff_My" valueReference="337" description="Cutoff (Hz) of the first-order low-pass on this component of F_c; 0: no filter" causality="parameter" variability="tunable" initial="exact" unit="1/s" min="0.0" start="0.0"/>
    <Float64 name="wrench_cutoff_Mz" valueReference="338" description="Cutoff (Hz) of the first-order low-pass on this component of F_c; 0: no filter" causality="parameter" variability="tunable" initial="exact" unit="1/s" min="0.0" start="0.0"/>
    <Float64 name="ft_bias_Fx" valueReference="339" description="Bias subtracted from this component of F_c (before the tare offset)" causality="parameter" variability="tunable" initial="exact" unit="N" start="0.0"/>
    <Float64 name="ft_bias_Fz" valueReference="340" description="Bias subtracted from this component of F_c (before the tare offset)" causality="parameter" variability="tunable" initial="exact" unit="N" start="0.0"/>
    <Float64 name="ft_bias_My" valueReference="341" description="Bias subtracted from this component of F_c (before the tare offset)" causality="parameter" variability="tunable" initial="exact" unit="N.m" start="0.0"/>
    <Float64 name="ft_bias_Mz" valueReference="342" description="Bias subtracted from this component of F_c (before the tare offset)" causality="parameter" variability="tunable" initial="exact" unit="N.m" start="0.0"/>
    <Float64 name="ee_mass" valueReference="343" description="Mass of the end effector after the F/T sensor (foot plate), removed from F_c at the measured pose; 0: none" causality="parameter" variability="tunable" initial="exact" unit="kg" min="0.0" max="50.0" start="0.0"/>
    <Float64 name="ee_com_x" valueReference="344" description="End effector after the F/T sensor: centre of mass in the sensor frame" causality="parameter" variability="tunable" initial="exact" unit="m" min="-2.0" max="2.0" start="0.0"/>
    <Float64 name="ee_com_y" valueReference="345" description="End effector after the F/T sensor: centre of mass in the sensor frame" causality="parameter" variability="tunable" initial="exact" unit="m" min="-2.0" max="2.0" start="0.0"/>
    <Float64 name="ee_com_z" valueReference="346" description="End effector after the F/T sensor: centre of mass in the sensor frame" causality="parameter" variability="tunable" initial="exact" unit="m" min="-2.0" max="2.0" start="0.0"/>
    <Float64 name="ft_origin_x" valueReference="347" description="Origin of the F/T sensor frame in the platform (mobile) frame" causality="parameter" variability="tunable" initial="exact" unit="m" min="-2.0" max="2.0" start="0.0"/>
    <Float64 name="ft_origin_y" valueReference="348" description="Origin of the F/T sensor frame in the platform (mobile) frame" causality="parameter" variability="tunable" initial="exact" unit="m" min="-2.0" max="2.0" start="0.0"/>
    <Float64 name="ft_origin_z" valueReference="349" description="Origin of the F/T sensor frame in the platform (mobile) frame" causality="parameter" variability="tunable" initial="exact" unit="m" min="-2.0" max="2.0" start="0.0"/>
    <Float64 name="ft_roll" valueReference="350" description="Orientation of the F/T sensor frame on the platform: R_s = Rz(yaw) Ry(pitch) Rx(roll)" causality="parameter" variability="tunable" initial="exact" unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    <Float64 name="ft_pitch" valueReference="351" description="Orientation of the F/T sensor frame on the platform: R_s = Rz(yaw) Ry(pitch) Rx(roll)" causality="parameter" variability="tunable" initial="exact" unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    <Float64 name="ft_yaw" valueReference="352" description="Orientation of the F/T sensor frame on the platform: R_s = Rz(yaw) Ry(pitch) Rx(roll)" causality="parameter" variability="tunable" initial="exact" unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    <Float64 name="wrench_limit_force" valueReference="353" description="Admittance saturation: beyond this |(Fx, Fz)| of the conditioned wrench the admittance holds; 0: no limit" causality="parameter" variability="tunable" initial="exact" unit="N" min="0.0" start="0.0"/>
    <Float64 name="wrench_limit_moment" valueReference="354" description="Admittance saturation: beyond this |(My, Mz)| of the conditioned wrench the admittance holds; 0: no limit" causality="parameter" variability="tunable" initial="exact" unit="N.m" min="0.0" start="0.0"/>
    <Boolean name="selected_x" valueReference="355" description="Admittance acts on this axis; false: e_F = 0 on it, so at rest X_a = X_r there" causality="parameter" variability="tunable" initial="exact" start="true"/>
    <Boolean name="selected_z" valueReference="356" description="Admittance acts on this axis; false: e_F = 0 on it, so at rest X_a = X_r there" causality="parameter" variability="tunable" initial="exact" start="true"/>
    <Boolean name="selected_theta" valueReference="357" description="Admittance acts on this axis; false: e_F = 0 on it, so at rest X_a = X_r there" causality="parameter" variability="tunable" initial="exact" start="true"/>
    <Boolean name="selected_psi" valueReference="358" description="Admittance acts on this axis; false: e_F = 0 on it, so at rest X_a = X_r there" causality="parameter" variability="tunable" initial="exact" start="true"/>
    <Int32 name="anti_chatter" valueReference="359" description="Not in the paper (default 0, the published Algorithm 1): 1 hysteresis (return only while minOmega_a and minOmega_c &gt; Omega_lim + anti_chatter_band), 2 dwell (return only anti_chatter_dwell cycles after the last avoiding move)" causality="parameter" variability="tunable" initial="exact" start="0"/>
    <Float64 name="anti_chatter_band" valueReference="360" description="Hysteresis band above Omega_lim of anti_chatter = 1" causality="parameter" variability="tunable" initial="exact" unit="deg" min="0.0" max="45.0" start="0.5"/>
    <Int32 name="anti_chatter_dwell" valueReference="361" description="Dwell (cycles, 1..60000) of anti_chatter = 2" causality="parameter" variability="tunable" initial="exact" start="50"/>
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
    <Output valueReference="131" dependencies=""/>
    <Output valueReference="132" dependencies=""/>
    <Output valueReference="133" dependencies=""/>
    <Output valueReference="134" dependencies=""/>
    <Output valueReference="135" dependencies=""/>
    <Output valueReference="136" dependencies=""/>
    <Output valueReference="137" dependencies=""/>
    <Output valueReference="138" dependencies=""/>
    <Output valueReference="139" dependencies=""/>
    <Output valueReference="140" dependencies=""/>
    <Output valueReference="141" dependencies=""/>
    <Output valueReference="142" dependencies=""/>
    <Output valueReference="143" dependencies=""/>
    <Output valueReference="144" dependencies=""/>
    <Output valueReference="145" dependencies=""/>
    <Output valueReference="146" dependencies=""/>
    <InitialUnknown valueReference="101" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="102" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="103" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="104" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="105" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="106" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="107" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="108" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="109" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="110" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="111" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="112" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="113" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="114" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="115" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="116" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="117" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="118" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="119" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="120" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="121" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="122" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="123" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="124" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="125" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="126" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="127" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="128" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="129" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="130" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="131" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="132" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="133" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="134" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="135" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="136" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="137" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="138" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="139" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="140" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="141" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="142" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="143" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="144" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="145" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
    <InitialUnknown valueReference="146" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
  </ModelStructure>
</fmiModelDescription>
