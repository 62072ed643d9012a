<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="PismcController" guid="{67a8f564-8e22-c5bf-1c9e-26e183701c32}" description="Proportional-Integral Sliding Mode Control of the hydraulic 3-DOF arm with the chattering-free continuous switching function, and the Independent Joint Control baseline. Sampled-data: each doStep(t_k, h) samples the inputs at t_k, computes u_k and holds it over [t_k, t_k+h]; outputs do not depend directly on inputs. Couple controller first, then plant (Gauss-Seidel): set the controller's inputs from the plant's outputs at t_k, step the controller, pass u to the plant, step the plant. A Jacobi master adds one sample of delay." author="hydro-pismc" version="0.1.0" copyright="Copyright 2026 hydro-pismc" license="MIT OR Apache-2.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="PismcController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit rad="1" s="-1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit rad="1" s="-2"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="bar" factor="1e-5"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
    </Unit>
    <Unit name="m3/(s.Pa)">
      <BaseUnit kg="-1" m="4" s="1"/>
    </Unit>
    <Unit name="m3/rad">
      <BaseUnit m="3" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m/rad3">
      <BaseUnit kg="1" m="2" s="-2" rad="-3"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="m/V">
      <BaseUnit kg="-1" m="-1" s="3" A="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="rad/s3">
      <BaseUnit rad="1" s="-3"/>
    </Unit>
    <Unit name="V/rad">
      <BaseUnit kg="1" m="2" s="-3" A="-1" rad="-1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: always reported"/>
    <Category name="logStatusWarning" description="Warnings: gamma below the certificate's bounds, command at the valve limit"/>
    <Category name="logStatusDiscard" description="Declined requests (fmi2Discard): a step or a status query the FMU cannot answer to its accuracy"/>
    <Category name="logEvents" description="Design results at initialization"/>
    <Category name="logCalls" description="Every FMI call with its arguments"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="4.0" stepSize="0.0001"/>
  <ModelVariables>
    <ScalarVariable name="theta_m[1]" valueReference="1" causality="input" variability="continuous" description="Motor angle theta_m (plant output), joint 1; sampled at the start of each doStep">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="theta_m[2]" valueReference="2" causality="input" variability="continuous" description="Motor angle theta_m (plant output), joint 2; sampled at the start of each doStep">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="theta_m[3]" valueReference="3" causality="input" variability="continuous" description="Motor angle theta_m (plant output), joint 3; sampled at the start of each doStep">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_m[1]" valueReference="4" causality="input" variability="continuous" description="Motor speed (plant output), joint 1; sampled at the start of each doStep">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_m[2]" valueReference="5" causality="input" variability="continuous" description="Motor speed (plant output), joint 2; sampled at the start of each doStep">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_m[3]" valueReference="6" causality="input" variability="continuous" description="Motor speed (plant output), joint 3; sampled at the start of each doStep">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_m[1]" valueReference="7" causality="input" variability="continuous" description="Motor acceleration (plant output), joint 1; sampled at the start of each doStep">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_m[2]" valueReference="8" causality="input" variability="continuous" description="Motor acceleration (plant output), joint 2; sampled at the start of each doStep">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_m[3]" valueReference="9" causality="input" variability="continuous" description="Motor acceleration (plant output), joint 3; sampled at the start of each doStep">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="theta_ref[1]" valueReference="10" causality="input" variability="continuous" description="External desired link angle, joint 1 (used when external_reference is true)">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="theta_ref[2]" valueReference="11" causality="input" variability="continuous" description="External desired link angle, joint 2 (used when external_reference is true)">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="theta_ref[3]" valueReference="12" causality="input" variability="continuous" description="External desired link angle, joint 3 (used when external_reference is true)">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_ref[1]" valueReference="13" causality="input" variability="continuous" description="External desired link speed, joint 1 (used when external_reference is true)">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_ref[2]" valueReference="14" causality="input" variability="continuous" description="External desired link speed, joint 2 (used when external_reference is true)">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_ref[3]" valueReference="15" causality="input" variability="continuous" description="External desired link speed, joint 3 (used when external_reference is true)">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_ref[1]" valueReference="16" causality="input" variability="continuous" description="External desired link acceleration, joint 1 (used when external_reference is true)">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_ref[2]" valueReference="17" causality="input" variability="continuous" description="External desired link acceleration, joint 2 (used when external_reference is true)">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_ref[3]" valueReference="18" causality="input" variability="continuous" description="External desired link acceleration, joint 3 (used when external_reference is true)">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="jerk_ref[1]" valueReference="19" causality="input" variability="continuous" description="External desired link jerk, joint 1 (used when external_reference is true)">
      <Real unit="rad/s3" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="jerk_ref[2]" valueReference="20" causality="input" variability="continuous" description="External desired link jerk, joint 2 (used when external_reference is true)">
      <Real unit="rad/s3" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="jerk_ref[3]" valueReference="21" causality="input" variability="continuous" description="External desired link jerk, joint 3 (used when external_reference is true)">
      <Real unit="rad/s3" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="u[1]" valueReference="31" causality="output" variability="discrete" description="Servo-valve command, held over [t_k, t_k+h], joint 1">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="u[2]" valueReference="32" causality="output" variability="discrete" description="Servo-valve command, held over [t_k, t_k+h], joint 2">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="u[3]" valueReference="33" causality="output" variability="discrete" description="Servo-valve command, held over [t_k, t_k+h], joint 3">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="sigma[1]" valueReference="34" causality="output" variability="discrete" description="Sliding variable sigma = C Z - xi at t_k (zero under IJC), joint 1">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="sigma[2]" valueReference="35" causality="output" variability="discrete" description="Sliding variable sigma = C Z - xi at t_k (zero under IJC), joint 2">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="sigma[3]" valueReference="36" causality="output" variability="discrete" description="Sliding variable sigma = C Z - xi at t_k (zero under IJC), joint 3">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="theta_d[1]" valueReference="37" causality="output" variability="discrete" description="Desired link angle at t_k, joint 1">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="theta_d[2]" valueReference="38" causality="output" variability="discrete" description="Desired link angle at t_k, joint 2">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="theta_d[3]" valueReference="39" causality="output" variability="discrete" description="Desired link angle at t_k, joint 3">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="e[1]" valueReference="40" causality="output" variability="discrete" description="Link tracking error theta - theta_d at t_k, joint 1">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="e[2]" valueReference="41" causality="output" variability="discrete" description="Link tracking error theta - theta_d at t_k, joint 2">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="e[3]" valueReference="42" causality="output" variability="discrete" description="Link tracking error theta - theta_d at t_k, joint 3">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="law" valueReference="301" causality="parameter" variability="fixed" initial="exact" description="Control law: 1 = pismc_continuous (PISMC with the continuous switching function (25)), 2 = pismc_sign (PISMC with the sign function), 3 = ijc (the Independent Joint Control baseline, eq. 26)">
      <Integer min="1" max="3" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="clip_per_component" valueReference="401" causality="parameter" variability="fixed" initial="exact" description="Clip each command component alone instead of the direction-preserving limit (shows the failure of MODEL.md 7.2)">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="nominal_at_goal" valueReference="402" causality="parameter" variability="fixed" initial="exact" description="Nominal pose = theta_goal; false: use nominal_theta">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="external_reference" valueReference="403" causality="parameter" variability="fixed" initial="exact" description="Track the *_ref inputs instead of the built-in septic move">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="gamma_from_certificate" valueReference="404" causality="parameter" variability="fixed" initial="exact" description="gamma = gamma_margin x the certificate's lower bounds; false: use gamma[i]">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="gamma[1]" valueReference="100" causality="parameter" variability="tunable" initial="exact" description="Switching gain gamma1 (used when gamma_from_certificate is false)">
      <Real unit="1" min="0.0" start="46.094"/>
    </ScalarVariable>
    <ScalarVariable name="gamma[2]" valueReference="101" causality="parameter" variability="tunable" initial="exact" description="Switching gain gamma2 (used when gamma_from_certificate is false)">
      <Real unit="1" min="0.0" start="43.607"/>
    </ScalarVariable>
    <ScalarVariable name="gamma[3]" valueReference="102" causality="parameter" variability="tunable" initial="exact" description="Switching gain gamma3 (used when gamma_from_certificate is false)">
      <Real unit="1" min="0.0" start="6.206"/>
    </ScalarVariable>
    <ScalarVariable name="gamma_margin" valueReference="103" causality="parameter" variability="fixed" initial="exact" description="Factor over the certificate's gamma bounds">
      <Real unit="1" min="0.0" start="1.1"/>
    </ScalarVariable>
    <ScalarVariable name="delta0[1]" valueReference="104" causality="parameter" variability="tunable" initial="exact" description="Boundary-layer width delta0 of the continuous law, joint 1 (&gt; 0)">
      <Real unit="V" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="delta0[2]" valueReference="105" causality="parameter" variability="tunable" initial="exact" description="Boundary-layer width delta0 of the continuous law, joint 2 (&gt; 0)">
      <Real unit="V" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="delta0[3]" valueReference="106" causality="parameter" variability="tunable" initial="exact" description="Boundary-layer width delta0 of the continuous law, joint 3 (&gt; 0)">
      <Real unit="V" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="delta1[1]" valueReference="107" causality="parameter" variability="tunable" initial="exact" description="Error-dependent boundary-layer term delta1 of the continuous law, joint 1">
      <Real unit="V/rad" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="delta1[2]" valueReference="108" causality="parameter" variability="tunable" initial="exact" description="Error-dependent boundary-layer term delta1 of the continuous law, joint 2">
      <Real unit="V/rad" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="delta1[3]" valueReference="109" causality="parameter" variability="tunable" initial="exact" description="Error-dependent boundary-layer term delta1 of the continuous law, joint 3">
      <Real unit="V/rad" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="poles[1]" valueReference="110" causality="parameter" variability="fixed" initial="exact" description="Closed-loop pole 1 of every joint's error dynamics (must be negative)">
      <Real unit="1/s" start="-10.0"/>
    </ScalarVariable>
    <ScalarVariable name="poles[2]" valueReference="111" causality="parameter" variability="fixed" initial="exact" description="Closed-loop pole 2 of every joint's error dynamics (must be negative)">
      <Real unit="1/s" start="-15.0"/>
    </ScalarVariable>
    <ScalarVariable name="poles[3]" valueReference="112" causality="parameter" variability="fixed" initial="exact" description="Closed-loop pole 3 of every joint's error dynamics (must be negative)">
      <Real unit="1/s" start="-20.0"/>
    </ScalarVariable>
    <ScalarVariable name="nominal_payload" valueReference="114" causality="parameter" variability="fixed" initial="exact" description="Payload of the nominal model">
      <Real unit="kg" min="0.0" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="nominal_pl_ratio" valueReference="115" causality="parameter" variability="fixed" initial="exact" description="Load pressure of the nominal model as a fraction of Ps (sets Kq)">
      <Real unit="1" min="-0.99" max="0.99" start="0.4"/>
    </ScalarVariable>
    <ScalarVariable name="nominal_theta[1]" valueReference="116" causality="parameter" variability="fixed" initial="exact" description="Nominal pose, joint 1 (used when nominal_at_goal is false)">
      <Real unit="rad" displayUnit="deg" start="1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="nominal_theta[2]" valueReference="117" causality="parameter" variability="fixed" initial="exact" description="Nominal pose, joint 2 (used when nominal_at_goal is false)">
      <Real unit="rad" displayUnit="deg" start="-1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="nominal_theta[3]" valueReference="118" causality="parameter" variability="fixed" initial="exact" description="Nominal pose, joint 3 (used when nominal_at_goal is false)">
      <Real unit="rad" displayUnit="deg" start="0.7853981633974483"/>
    </ScalarVariable>
    <ScalarVariable name="theta_start[1]" valueReference="119" causality="parameter" variability="fixed" initial="exact" description="Start of the built-in move, joint 1">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="theta_start[2]" valueReference="120" causality="parameter" variability="fixed" initial="exact" description="Start of the built-in move, joint 2">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="theta_start[3]" valueReference="121" causality="parameter" variability="fixed" initial="exact" description="Start of the built-in move, joint 3">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="theta_goal[1]" valueReference="122" causality="parameter" variability="fixed" initial="exact" description="Goal of the built-in move, joint 1">
      <Real unit="rad" displayUnit="deg" start="1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="theta_goal[2]" valueReference="123" causality="parameter" variability="fixed" initial="exact" description="Goal of the built-in move, joint 2">
      <Real unit="rad" displayUnit="deg" start="-1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="theta_goal[3]" valueReference="124" causality="parameter" variability="fixed" initial="exact" description="Goal of the built-in move, joint 3">
      <Real unit="rad" displayUnit="deg" start="0.7853981633974483"/>
    </ScalarVariable>
    <ScalarVariable name="move_time" valueReference="125" causality="parameter" variability="fixed" initial="exact" description="Duration T of the built-in septic move (&gt; 0)">
      <Real unit="s" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="ijc_payload" valueReference="126" causality="parameter" variability="fixed" initial="exact" description="Payload at which IJC lumps the link inertia into J_eff">
      <Real unit="kg" min="0.0" start="5.0"/>
    </ScalarVariable>
    <ScalarVariable name="m2" valueReference="130" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Upper-arm mass m2 (&gt;= 0)">
      <Real unit="kg" min="0.0" start="17.4"/>
    </ScalarVariable>
    <ScalarVariable name="m3" valueReference="131" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Forearm mass m3 (&gt;= 0)">
      <Real unit="kg" min="0.0" start="4.8"/>
    </ScalarVariable>
    <ScalarVariable name="l2" valueReference="132" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Shoulder-to-elbow length l2 (&gt;= 0)">
      <Real unit="m" min="0.0" start="0.4318"/>
    </ScalarVariable>
    <ScalarVariable name="l3" valueReference="133" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Elbow-to-wrist length l3 (&gt;= 0)">
      <Real unit="m" min="0.0" start="0.4331"/>
    </ScalarVariable>
    <ScalarVariable name="lc2" valueReference="134" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Upper-arm COM distance from the shoulder lc2 (&gt;= 0)">
      <Real unit="m" min="0.0" start="0.068"/>
    </ScalarVariable>
    <ScalarVariable name="lc3" valueReference="135" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Forearm COM distance from the elbow lc3 (&gt;= 0)">
      <Real unit="m" min="0.0" start="0.07"/>
    </ScalarVariable>
    <ScalarVariable name="I1" valueReference="136" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Link 1 inertia about the waist axis I1 (&gt;= 0)">
      <Real unit="kg.m2" min="0.0" start="0.35"/>
    </ScalarVariable>
    <ScalarVariable name="Ia2" valueReference="137" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Link 2 COM inertia along the link Ia2 (&gt;= 0)">
      <Real unit="kg.m2" min="0.0" start="0.13"/>
    </ScalarVariable>
    <ScalarVariable name="In2" valueReference="138" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Link 2 COM inertia, in-plane normal In2 (&gt;= 0)">
      <Real unit="kg.m2" min="0.0" start="0.524"/>
    </ScalarVariable>
    <ScalarVariable name="Ij2" valueReference="139" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Link 2 COM inertia about the joint axis Ij2 (&gt;= 0)">
      <Real unit="kg.m2" min="0.0" start="0.539"/>
    </ScalarVariable>
    <ScalarVariable name="Ia3" valueReference="140" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Link 3 COM inertia along the link Ia3 (&gt;= 0)">
      <Real unit="kg.m2" min="0.0" start="0.0125"/>
    </ScalarVariable>
    <ScalarVariable name="In3" valueReference="141" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Link 3 COM inertia, in-plane normal In3 (&gt;= 0)">
      <Real unit="kg.m2" min="0.0" start="0.066"/>
    </ScalarVariable>
    <ScalarVariable name="Ij3" valueReference="142" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Link 3 COM inertia about the joint axis Ij3 (&gt;= 0)">
      <Real unit="kg.m2" min="0.0" start="0.066"/>
    </ScalarVariable>
    <ScalarVariable name="g0" valueReference="143" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Gravitational acceleration g0 (&gt;= 0)">
      <Real unit="m/s2" min="0.0" start="9.81"/>
    </ScalarVariable>
    <ScalarVariable name="beta_e" valueReference="144" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Effective bulk modulus of the oil beta_e (&gt; 0)">
      <Real unit="Pa" start="690000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="Vt" valueReference="145" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Total compressed volume Vt (&gt; 0)">
      <Real unit="m3" start="5e-5"/>
    </ScalarVariable>
    <ScalarVariable name="Kt" valueReference="146" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Total leakage coefficient Kt (&gt;= 0)">
      <Real unit="m3/(s.Pa)" min="0.0" start="1e-12"/>
    </ScalarVariable>
    <ScalarVariable name="Dm" valueReference="147" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Motor displacement Dm (&gt; 0)">
      <Real unit="m3/rad" start="1.6e-6"/>
    </ScalarVariable>
    <ScalarVariable name="Jm" valueReference="148" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Motor + gear inertia, motor side Jm (&gt; 0)">
      <Real unit="kg.m2" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="Bm" valueReference="149" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Viscous damping, motor side Bm (&gt;= 0)">
      <Real unit="N.m.s/rad" min="0.0" start="0.003"/>
    </ScalarVariable>
    <ScalarVariable name="G" valueReference="150" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Torsional spring G (&gt;= 0)">
      <Real unit="N.m/rad" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="Gn" valueReference="151" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Cubic torsional spring Gn (&gt;= 0)">
      <Real unit="N.m/rad3" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="ng" valueReference="152" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Inverse gear ratio ng (theta = ng theta_m) (&gt; 0)">
      <Real unit="1" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="Cd" valueReference="153" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Valve discharge coefficient Cd (&gt; 0)">
      <Real unit="1" start="0.61"/>
    </ScalarVariable>
    <ScalarVariable name="w" valueReference="154" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Valve area gradient w (&gt; 0)">
      <Real unit="m" start="0.0024"/>
    </ScalarVariable>
    <ScalarVariable name="rho" valueReference="155" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Oil density rho (&gt; 0)">
      <Real unit="kg/m3" start="870.0"/>
    </ScalarVariable>
    <ScalarVariable name="Ps" valueReference="156" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Supply pressure Ps (&gt; 0)">
      <Real unit="Pa" start="21000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="Kv" valueReference="157" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Spool displacement per volt Kv (&gt; 0)">
      <Real unit="m/V" start="5e-5"/>
    </ScalarVariable>
    <ScalarVariable name="u_max" valueReference="158" causality="parameter" variability="fixed" initial="exact" description="Controller's model: Valve command limit u_max (&gt; 0)">
      <Real unit="V" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="alpha" valueReference="200" causality="calculatedParameter" variability="fixed" description="Certificate alpha = max ||B+ (A - Abar)|| over the sampled payloads, poses and load pressures">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="beta_s" valueReference="201" causality="calculatedParameter" variability="fixed" description="Certificate beta_s = max (1 - lambda_min(sym(C B (C Bbar)^-1)))">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="gamma_min[1]" valueReference="202" causality="calculatedParameter" variability="fixed" description="Certificate lower bound on gamma1">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="gamma_min[2]" valueReference="203" causality="calculatedParameter" variability="fixed" description="Certificate lower bound on gamma2">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="gamma_min[3]" valueReference="204" causality="calculatedParameter" variability="fixed" description="Certificate lower bound on gamma3">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="gamma_effective[1]" valueReference="205" causality="calculatedParameter" variability="fixed" description="Switching gain gamma1 in use">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="gamma_effective[2]" valueReference="206" causality="calculatedParameter" variability="fixed" description="Switching gain gamma2 in use">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="gamma_effective[3]" valueReference="207" causality="calculatedParameter" variability="fixed" description="Switching gain gamma3 in use">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="gamma_certified" valueReference="405" causality="calculatedParameter" variability="fixed" description="The gamma in use exceed the certificate's bounds (a warning is logged when they do not)">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="compensate_delay" valueReference="406" causality="parameter" variability="tunable" initial="exact" description="For masters that give the plant u one sample late (Jacobi: libcosim, Ecos, PyFMI's Master): doStep(t_k, h) outputs the command for the next interval, computed at the plant state predicted for t_k + h from the inputs at t_k, the command in force and the controller's own model. Leave false under a Gauss-Seidel master (controller first)">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="prediction_payload" valueReference="160" causality="parameter" variability="tunable" initial="exact" description="Payload of the model compensate_delay predicts with: the payload expected (the prediction is best when it is the payload held)">
      <Real unit="kg" min="0.0" start="10.0"/>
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
    </Outputs>
    <InitialUnknowns>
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
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
      <Unknown index="96" dependencies=""/>
      <Unknown index="97" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="100" dependencies=""/>
      <Unknown index="101" dependencies=""/>
      <Unknown index="102" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
