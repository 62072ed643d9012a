<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="HydraulicManipulator" guid="{d7569311-9746-8fe6-eab9-b467c60f77ff}" description="3-DOF revolute arm driven by electrohydraulic rotary actuators (servo valve, compressible oil, leakage, gear): the integrated link + actuator model, payload 0-10 kg. Outputs depend on the state; alpha_m and tau also directly on the external load inputs tau_ext and f_tip (no direct feedthrough from u)." author="hydro-pismc" version="0.1.0" copyright="Copyright 2026 hydro-pismc" license="MIT OR Apache-2.0" variableNamingConvention="structured" numberOfEventIndicators="15">
  <ModelExchange modelIdentifier="HydraulicManipulator" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="HydraulicManipulator" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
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
    <Unit name="Pa/s">
      <BaseUnit kg="1" m="-1" s="-3"/>
      <DisplayUnit name="bar/s" factor="1e-5"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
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
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: always reported"/>
    <Category name="logStatusWarning" description="Warnings: pressure clamp, limit excursions"/>
    <Category name="logStatusDiscard" description="Declined requests (fmi2Discard): a step or a status query the FMU cannot answer to its accuracy"/>
    <Category name="logEvents" description="Physical events: limit excursions entered and left, pressure saturation"/>
    <Category name="logCalls" description="Every FMI call with its arguments"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="4.0" stepSize="0.0001"/>
  <ModelVariables>
    <ScalarVariable name="u[1]" valueReference="1" causality="input" variability="continuous" description="Servo-valve command of joint 1 (clamped to +-u_max inside)">
      <Real unit="V" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="u[2]" valueReference="2" causality="input" variability="continuous" description="Servo-valve command of joint 2 (clamped to +-u_max inside)">
      <Real unit="V" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="u[3]" valueReference="3" causality="input" variability="continuous" description="Servo-valve command of joint 3 (clamped to +-u_max inside)">
      <Real unit="V" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_ext[1]" valueReference="4" causality="input" variability="continuous" description="External torque on link 1 about joint 1's axis, positive in the sense of positive theta[1]; adds to the actuator's torque (held over the step like u)">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_ext[2]" valueReference="5" causality="input" variability="continuous" description="External torque on link 2 about joint 2's axis, positive in the sense of positive theta[2]; adds to the actuator's torque (held over the step like u)">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_ext[3]" valueReference="6" causality="input" variability="continuous" description="External torque on link 3 about joint 3's axis, positive in the sense of positive theta[3]; adds to the actuator's torque (held over the step like u)">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f_tip[1]" valueReference="7" causality="input" variability="continuous" description="External force at the wrist centre, base-frame component 1 (x, y, z; z up), acting on the joints as J(theta)^T f_tip (held over the step like u)">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f_tip[2]" valueReference="8" causality="input" variability="continuous" description="External force at the wrist centre, base-frame component 2 (x, y, z; z up), acting on the joints as J(theta)^T f_tip (held over the step like u)">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f_tip[3]" valueReference="9" causality="input" variability="continuous" description="External force at the wrist centre, base-frame component 3 (x, y, z; z up), acting on the joints as J(theta)^T f_tip (held over the step like u)">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="theta_m[1]" valueReference="11" causality="output" variability="continuous" description="Motor angle theta_m (paper state X, 1st entry), joint 1">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_m[2]" valueReference="12" causality="output" variability="continuous" description="Motor angle theta_m (paper state X, 1st entry), joint 2">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_m[3]" valueReference="13" causality="output" variability="continuous" description="Motor angle theta_m (paper state X, 1st entry), joint 3">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="omega_m[1]" valueReference="14" causality="output" variability="continuous" description="Motor speed dtheta_m/dt (paper state X, 2nd entry), joint 1">
      <Real derivative="10" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega_m[2]" valueReference="15" causality="output" variability="continuous" description="Motor speed dtheta_m/dt (paper state X, 2nd entry), joint 2">
      <Real derivative="11" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega_m[3]" valueReference="16" causality="output" variability="continuous" description="Motor speed dtheta_m/dt (paper state X, 2nd entry), joint 3">
      <Real derivative="12" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_m[1]" valueReference="17" causality="output" variability="continuous" description="Motor acceleration d2theta_m/dt2 (paper state X, 3rd entry), joint 1">
      <Real derivative="13" unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_m[2]" valueReference="18" causality="output" variability="continuous" description="Motor acceleration d2theta_m/dt2 (paper state X, 3rd entry), joint 2">
      <Real derivative="14" unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_m[3]" valueReference="19" causality="output" variability="continuous" description="Motor acceleration d2theta_m/dt2 (paper state X, 3rd entry), joint 3">
      <Real derivative="15" unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="theta[1]" valueReference="20" causality="output" variability="continuous" description="Link angle theta = ng theta_m (upright zero), joint 1">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="theta[2]" valueReference="21" causality="output" variability="continuous" description="Link angle theta = ng theta_m (upright zero), joint 2">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="theta[3]" valueReference="22" causality="output" variability="continuous" description="Link angle theta = ng theta_m (upright zero), joint 3">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="omega[1]" valueReference="23" causality="output" variability="continuous" description="Link speed, joint 1">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega[2]" valueReference="24" causality="output" variability="continuous" description="Link speed, joint 2">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega[3]" valueReference="25" causality="output" variability="continuous" description="Link speed, joint 3">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="p_L[1]" valueReference="26" causality="output" variability="continuous" description="Load pressure P_L, joint 1">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="p_L[2]" valueReference="27" causality="output" variability="continuous" description="Load pressure P_L, joint 2">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="p_L[3]" valueReference="28" causality="output" variability="continuous" description="Load pressure P_L, joint 3">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="tau[1]" valueReference="29" causality="output" variability="continuous" description="Link-side joint torque the actuator delivers, T = M(theta) theta'' + c + g - T_ext, joint 1">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[2]" valueReference="30" causality="output" variability="continuous" description="Link-side joint torque the actuator delivers, T = M(theta) theta'' + c + g - T_ext, joint 2">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[3]" valueReference="31" causality="output" variability="continuous" description="Link-side joint torque the actuator delivers, T = M(theta) theta'' + c + g - T_ext, joint 3">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="p_tip[1]" valueReference="32" causality="output" variability="continuous" description="Wrist-centre position, base-frame component 1 (origin at the shoulder joint on the waist axis, z up)">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p_tip[2]" valueReference="33" causality="output" variability="continuous" description="Wrist-centre position, base-frame component 2 (origin at the shoulder joint on the waist axis, z up)">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p_tip[3]" valueReference="34" causality="output" variability="continuous" description="Wrist-centre position, base-frame component 3 (origin at the shoulder joint on the waist axis, z up)">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="v_tip[1]" valueReference="35" causality="output" variability="continuous" description="Wrist-centre velocity J(theta) dtheta/dt, base-frame component 1">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_tip[2]" valueReference="36" causality="output" variability="continuous" description="Wrist-centre velocity J(theta) dtheta/dt, base-frame component 2">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v_tip[3]" valueReference="37" causality="output" variability="continuous" description="Wrist-centre velocity J(theta) dtheta/dt, base-frame component 3">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="der(p_L[1])" valueReference="38" causality="local" variability="continuous" description="Load-pressure rate dP_L/dt = (4 beta_e/Vt)(Kq xv - Dm omega_m - Kt P_L), joint 1">
      <Real derivative="25" unit="Pa/s"/>
    </ScalarVariable>
    <ScalarVariable name="der(p_L[2])" valueReference="39" causality="local" variability="continuous" description="Load-pressure rate dP_L/dt = (4 beta_e/Vt)(Kq xv - Dm omega_m - Kt P_L), joint 2">
      <Real derivative="26" unit="Pa/s"/>
    </ScalarVariable>
    <ScalarVariable name="der(p_L[3])" valueReference="40" causality="local" variability="continuous" description="Load-pressure rate dP_L/dt = (4 beta_e/Vt)(Kq xv - Dm omega_m - Kt P_L), joint 3">
      <Real derivative="27" unit="Pa/s"/>
    </ScalarVariable>
    <ScalarVariable name="payload" valueReference="100" causality="parameter" variability="tunable" initial="exact" description="Payload mp: end effector and load as a point mass at the wrist. Tunable: a grasp or release between steps keeps theta, omega, p_L and changes alpha_m and tau at once">
      <Real unit="kg" min="0.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="theta0[1]" valueReference="101" causality="parameter" variability="fixed" initial="exact" description="Initial link angle of joint 1; the arm starts at rest in equilibrium">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="theta0[2]" valueReference="102" causality="parameter" variability="fixed" initial="exact" description="Initial link angle of joint 2; the arm starts at rest in equilibrium">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="theta0[3]" valueReference="103" causality="parameter" variability="fixed" initial="exact" description="Initial link angle of joint 3; the arm starts at rest in equilibrium">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="m2" valueReference="110" causality="parameter" variability="fixed" initial="exact" description="Upper-arm mass m2 (&gt;= 0)">
      <Real unit="kg" min="0.0" start="17.4"/>
    </ScalarVariable>
    <ScalarVariable name="m3" valueReference="111" causality="parameter" variability="fixed" initial="exact" description="Forearm mass m3 (&gt;= 0)">
      <Real unit="kg" min="0.0" start="4.8"/>
    </ScalarVariable>
    <ScalarVariable name="l2" valueReference="112" causality="parameter" variability="fixed" initial="exact" description="Shoulder-to-elbow length l2 (&gt;= 0)">
      <Real unit="m" min="0.0" start="0.4318"/>
    </ScalarVariable>
    <ScalarVariable name="l3" valueReference="113" causality="parameter" variability="fixed" initial="exact" description="Elbow-to-wrist length l3 (&gt;= 0)">
      <Real unit="m" min="0.0" start="0.4331"/>
    </ScalarVariable>
    <ScalarVariable name="lc2" valueReference="114" causality="parameter" variability="fixed" initial="exact" description="Upper-arm COM distance from the shoulder lc2 (&gt;= 0)">
      <Real unit="m" min="0.0" start="0.068"/>
    </ScalarVariable>
    <ScalarVariable name="lc3" valueReference="115" causality="parameter" variability="fixed" initial="exact" description="Forearm COM distance from the elbow lc3 (&gt;= 0)">
      <Real unit="m" min="0.0" start="0.07"/>
    </ScalarVariable>
    <ScalarVariable name="I1" valueReference="116" causality="parameter" variability="fixed" initial="exact" description="Link 1 inertia about the waist axis I1 (&gt;= 0)">
      <Real unit="kg.m2" min="0.0" start="0.35"/>
    </ScalarVariable>
    <ScalarVariable name="Ia2" valueReference="117" causality="parameter" variability="fixed" initial="exact" description="Link 2 COM inertia along the link Ia2 (&gt;= 0)">
      <Real unit="kg.m2" min="0.0" start="0.13"/>
    </ScalarVariable>
    <ScalarVariable name="In2" valueReference="118" causality="parameter" variability="fixed" initial="exact" description="Link 2 COM inertia, in-plane normal In2 (&gt;= 0)">
      <Real unit="kg.m2" min="0.0" start="0.524"/>
    </ScalarVariable>
    <ScalarVariable name="Ij2" valueReference="119" causality="parameter" variability="fixed" initial="exact" description="Link 2 COM inertia about the joint axis Ij2 (&gt;= 0)">
      <Real unit="kg.m2" min="0.0" start="0.539"/>
    </ScalarVariable>
    <ScalarVariable name="Ia3" valueReference="120" causality="parameter" variability="fixed" initial="exact" description="Link 3 COM inertia along the link Ia3 (&gt;= 0)">
      <Real unit="kg.m2" min="0.0" start="0.0125"/>
    </ScalarVariable>
    <ScalarVariable name="In3" valueReference="121" causality="parameter" variability="fixed" initial="exact" description="Link 3 COM inertia, in-plane normal In3 (&gt;= 0)">
      <Real unit="kg.m2" min="0.0" start="0.066"/>
    </ScalarVariable>
    <ScalarVariable name="Ij3" valueReference="122" causality="parameter" variability="fixed" initial="exact" description="Link 3 COM inertia about the joint axis Ij3 (&gt;= 0)">
      <Real unit="kg.m2" min="0.0" start="0.066"/>
    </ScalarVariable>
    <ScalarVariable name="g0" valueReference="123" causality="parameter" variability="fixed" initial="exact" description="Gravitational acceleration g0 (&gt;= 0)">
      <Real unit="m/s2" min="0.0" start="9.81"/>
    </ScalarVariable>
    <ScalarVariable name="beta_e" valueReference="124" causality="parameter" variability="fixed" initial="exact" description="Effective bulk modulus of the oil beta_e (&gt; 0)">
      <Real unit="Pa" start="690000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="Vt" valueReference="125" causality="parameter" variability="fixed" initial="exact" description="Total compressed volume Vt (&gt; 0)">
      <Real unit="m3" start="5e-5"/>
    </ScalarVariable>
    <ScalarVariable name="Kt" valueReference="126" causality="parameter" variability="fixed" initial="exact" description="Total leakage coefficient Kt (&gt;= 0)">
      <Real unit="m3/(s.Pa)" min="0.0" start="1e-12"/>
    </ScalarVariable>
    <ScalarVariable name="Dm" valueReference="127" causality="parameter" variability="fixed" initial="exact" description="Motor displacement Dm (&gt; 0)">
      <Real unit="m3/rad" start="1.6e-6"/>
    </ScalarVariable>
    <ScalarVariable name="Jm" valueReference="128" causality="parameter" variability="fixed" initial="exact" description="Motor + gear inertia, motor side Jm (&gt; 0)">
      <Real unit="kg.m2" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="Bm" valueReference="129" causality="parameter" variability="fixed" initial="exact" description="Viscous damping, motor side Bm (&gt;= 0)">
      <Real unit="N.m.s/rad" min="0.0" start="0.003"/>
    </ScalarVariable>
    <ScalarVariable name="G" valueReference="130" causality="parameter" variability="fixed" initial="exact" description="Torsional spring G (&gt;= 0)">
      <Real unit="N.m/rad" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="Gn" valueReference="131" causality="parameter" variability="fixed" initial="exact" description="Cubic torsional spring Gn (&gt;= 0)">
      <Real unit="N.m/rad3" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="ng" valueReference="132" causality="parameter" variability="fixed" initial="exact" description="Inverse gear ratio ng (theta = ng theta_m) (&gt; 0)">
      <Real unit="1" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="Cd" valueReference="133" causality="parameter" variability="fixed" initial="exact" description="Valve discharge coefficient Cd (&gt; 0)">
      <Real unit="1" start="0.61"/>
    </ScalarVariable>
    <ScalarVariable name="w" valueReference="134" causality="parameter" variability="fixed" initial="exact" description="Valve area gradient w (&gt; 0)">
      <Real unit="m" start="0.0024"/>
    </ScalarVariable>
    <ScalarVariable name="rho" valueReference="135" causality="parameter" variability="fixed" initial="exact" description="Oil density rho (&gt; 0)">
      <Real unit="kg/m3" start="870.0"/>
    </ScalarVariable>
    <ScalarVariable name="Ps" valueReference="136" causality="parameter" variability="fixed" initial="exact" description="Supply pressure Ps (&gt; 0)">
      <Real unit="Pa" start="21000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="Kv" valueReference="137" causality="parameter" variability="fixed" initial="exact" description="Spool displacement per volt Kv (&gt; 0)">
      <Real unit="m/V" start="5e-5"/>
    </ScalarVariable>
    <ScalarVariable name="u_max" valueReference="138" causality="parameter" variability="fixed" initial="exact" description="Valve command limit u_max (&gt; 0)">
      <Real unit="V" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="integrator.max_step" valueReference="150" causality="parameter" variability="fixed" initial="exact" description="Largest classical-RK4 sub-step; each doStep starts from ceil(h/max_step) equal sub-steps, refined where a stiffness bound or the embedded error estimate (fmi2SetupExperiment tolerance, default 1e-6) requires, and lands exactly on t+h">
      <Real unit="s" start="0.0001"/>
    </ScalarVariable>
    <ScalarVariable name="limit_excursion[1]" valueReference="401" causality="output" variability="discrete" description="True while joint 1 is outside its Table 1 angle or speed limit (reported, never clamped)">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="limit_excursion[2]" valueReference="402" causality="output" variability="discrete" description="True while joint 2 is outside its Table 1 angle or speed limit (reported, never clamped)">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="limit_excursion[3]" valueReference="403" causality="output" variability="discrete" description="True while joint 3 is outside its Table 1 angle or speed limit (reported, never clamped)">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="pressure_saturated[1]" valueReference="404" causality="output" variability="discrete" description="True while joint 1's load pressure has reached the supply pressure in the flow direction (valve flow clamped to zero)">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="pressure_saturated[2]" valueReference="405" causality="output" variability="discrete" description="True while joint 2's load pressure has reached the supply pressure in the flow direction (valve flow clamped to zero)">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="pressure_saturated[3]" valueReference="406" causality="output" variability="discrete" description="True while joint 3's load pressure has reached the supply pressure in the flow direction (valve flow clamped to zero)">
      <Boolean/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="10" dependencies="10"/>
      <Unknown index="11" dependencies="11"/>
      <Unknown index="12" dependencies="12"/>
      <Unknown index="13" dependencies="13"/>
      <Unknown index="14" dependencies="14"/>
      <Unknown index="15" dependencies="15"/>
      <Unknown index="16" dependencies="4 7 8 10 11 12 13 14 15 25"/>
      <Unknown index="17" dependencies="5 6 7 8 9 10 11 12 13 14 15 26 27"/>
      <Unknown index="18" dependencies="5 6 7 8 9 10 11 12 13 14 15 26 27"/>
      <Unknown index="19" dependencies="10"/>
      <Unknown index="20" dependencies="11"/>
      <Unknown index="21" dependencies="12"/>
      <Unknown index="22" dependencies="13"/>
      <Unknown index="23" dependencies="14"/>
      <Unknown index="24" dependencies="15"/>
      <Unknown index="25" dependencies="25"/>
      <Unknown index="26" dependencies="26"/>
      <Unknown index="27" dependencies="27"/>
      <Unknown index="28" dependencies="4 7 8 10 11 12 13 14 15 25"/>
      <Unknown index="29" dependencies="5 6 7 8 9 10 11 12 13 14 15 26 27"/>
      <Unknown index="30" dependencies="5 6 7 8 9 10 11 12 13 14 15 26 27"/>
      <Unknown index="31" dependencies="10 11 12"/>
      <Unknown index="32" dependencies="10 11 12"/>
      <Unknown index="33" dependencies="11 12"/>
      <Unknown index="34" dependencies="10 11 12 13 14 15"/>
      <Unknown index="35" dependencies="10 11 12 13 14 15"/>
      <Unknown index="36" dependencies="11 12 14 15"/>
      <Unknown index="74" dependencies="10 13"/>
      <Unknown index="75" dependencies="11 14"/>
      <Unknown index="76" dependencies="12 15"/>
      <Unknown index="77" dependencies="25"/>
      <Unknown index="78" dependencies="26"/>
      <Unknown index="79" dependencies="27"/>
    </Outputs>
    <Derivatives>
      <Unknown index="13" dependencies="13"/>
      <Unknown index="14" dependencies="14"/>
      <Unknown index="15" dependencies="15"/>
      <Unknown index="16" dependencies="4 7 8 10 11 12 13 14 15 25"/>
      <Unknown index="17" dependencies="5 6 7 8 9 10 11 12 13 14 15 26 27"/>
      <Unknown index="18" dependencies="5 6 7 8 9 10 11 12 13 14 15 26 27"/>
      <Unknown index="37" dependencies="1 13 25"/>
      <Unknown index="38" dependencies="2 14 26"/>
      <Unknown index="39" dependencies="3 15 27"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="10" dependencies="41 66"/>
      <Unknown index="11" dependencies="42 66"/>
      <Unknown index="12" dependencies="43 66"/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies="4 7 8"/>
      <Unknown index="17" dependencies="5 6 7 8 9"/>
      <Unknown index="18" dependencies="5 6 7 8 9"/>
      <Unknown index="19" dependencies="41"/>
      <Unknown index="20" dependencies="42"/>
      <Unknown index="21" dependencies="43"/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies="41 61 64 65 66"/>
      <Unknown index="26" dependencies="40 42 43 44 45 46 47 48 49 57 61 64 65 66"/>
      <Unknown index="27" dependencies="40 42 43 45 47 49 57 61 64 65 66"/>
      <Unknown index="28" dependencies="4 7 8"/>
      <Unknown index="29" dependencies="5 6 7 8 9 40 42 43 44 45 46 47 48 49 57"/>
      <Unknown index="30" dependencies="5 6 7 8 9 40 42 43 45 47 49 57"/>
      <Unknown index="31" dependencies="41 42 43 46 47"/>
      <Unknown index="32" dependencies="41 42 43 46 47"/>
      <Unknown index="33" dependencies="42 43 46 47"/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies="1 41 58 59 60 61 64 65 66 67 68 69 70 71"/>
      <Unknown index="38" dependencies="2 40 42 43 44 45 46 47 48 49 57 58 59 60 61 64 65 66 67 68 69 70 71"/>
      <Unknown index="39" dependencies="3 40 42 43 45 47 49 57 58 59 60 61 64 65 66 67 68 69 70 71"/>
      <Unknown index="74" dependencies="41"/>
      <Unknown index="75" dependencies="42"/>
      <Unknown index="76" dependencies="43"/>
      <Unknown index="77" dependencies="1 41 61 64 65 66 70"/>
      <Unknown index="78" dependencies="2 40 42 43 44 45 46 47 48 49 57 61 64 65 66 70"/>
      <Unknown index="79" dependencies="3 40 42 43 45 47 49 57 61 64 65 66 70"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
