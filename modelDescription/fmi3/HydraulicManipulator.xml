<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="HydraulicManipulator" instantiationToken="{9373b3f8-b0ba-77aa-1e3e-37753f460351}" description="3-DOF revolute arm driven by electrohydraulic rotary actuators (servo valve, compressible oil, leakage, gear): the integrated link + actuator model, payload 0-10 kg. Outputs depend on the state; alpha_m and tau also directly on the external load inputs tau_ext and f_tip (no direct feedthrough from u)." author="hydro-pismc" version="0.1.0" copyright="Copyright 2026 hydro-pismc" license="MIT OR Apache-2.0" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="HydraulicManipulator" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" providesPerElementDependencies="false" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="HydraulicManipulator" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="u" valueReference="1" description="Servo-valve command of joint i (clamped to +-u_max inside)" causality="input" variability="continuous" unit="V" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="tau_ext" valueReference="4" description="External torque on link i about joint i's axis, positive in the sense of positive theta[i]; adds to the actuator's torque (held over the step like u)" causality="input" variability="continuous" unit="N.m" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="f_tip" valueReference="7" description="External force at the wrist centre, base-frame component i (x, y, z; z up), acting on the joints as J(theta)^T f_tip (held over the step like u)" causality="input" variability="continuous" unit="N" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="theta_m" valueReference="11" description="Motor angle theta_m (paper state X, 1st entry), joint i" causality="output" variability="continuous" unit="rad">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="omega_m" valueReference="14" description="Motor speed dtheta_m/dt (paper state X, 2nd entry), joint i" causality="output" variability="continuous" unit="rad/s" derivative="11">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="alpha_m" valueReference="17" description="Motor acceleration d2theta_m/dt2 (paper state X, 3rd entry), joint i" causality="output" variability="continuous" unit="rad/s2" derivative="14">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="theta" valueReference="20" description="Link angle theta = ng theta_m (upright zero), joint i" causality="output" variability="continuous" unit="rad" displayUnit="deg">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="omega" valueReference="23" description="Link speed, joint i" causality="output" variability="continuous" unit="rad/s" displayUnit="deg/s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="p_L" valueReference="26" description="Load pressure P_L, joint i" causality="output" variability="continuous" unit="Pa" displayUnit="bar">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="tau" valueReference="29" description="Link-side joint torque the actuator delivers, T = M(theta) theta'' + c + g - T_ext, joint i" causality="output" variability="continuous" unit="N.m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="p_tip" valueReference="32" description="Wrist-centre position, base-frame component i (origin at the shoulder joint on the waist axis, z up)" causality="output" variability="continuous" unit="m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="v_tip" valueReference="35" description="Wrist-centre velocity J(theta) dtheta/dt, base-frame component i" causality="output" variability="continuous" unit="m/s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="der(p_L)" valueReference="38" description="Load-pressure rate dP_L/dt = (4 beta_e/Vt)(Kq xv - Dm omega_m - Kt P_L), joint i" causality="local" variability="continuous" unit="Pa/s" derivative="26">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="payload" valueReference="100" description="Payload mp: end effector and load as a point mass at the wrist. Tunable: a grasp or release between steps keeps theta, omega, p_L and changes alpha_m and tau at once" causality="parameter" variability="tunable" initial="exact" unit="kg" min="0.0" max="10.0" start="0.0"/>
    <Float64 name="theta0" valueReference="101" description="Initial link angle of joint i; the arm starts at rest in equilibrium" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="m2" valueReference="110" description="Upper-arm mass m2 (&gt;= 0)" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0.0" start="17.4"/>
    <Float64 name="m3" valueReference="111" description="Forearm mass m3 (&gt;= 0)" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0.0" start="4.8"/>
    <Float64 name="l2" valueReference="112" description="Shoulder-to-elbow length l2 (&gt;= 0)" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.4318"/>
    <Float64 name="l3" valueReference="113" description="Elbow-to-wrist length l3 (&gt;= 0)" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.4331"/>
    <Float64 name="lc2" valueReference="114" description="Upper-arm COM distance from the shoulder lc2 (&gt;= 0)" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.068"/>
    <Float64 name="lc3" valueReference="115" description="Forearm COM distance from the elbow lc3 (&gt;= 0)" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.07"/>
    <Float64 name="I1" valueReference="116" description="Link 1 inertia about the waist axis I1 (&gt;= 0)" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0.0" start="0.35"/>
    <Float64 name="Ia2" valueReference="117" description="Link 2 COM inertia along the link Ia2 (&gt;= 0)" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0.0" start="0.13"/>
    <Float64 name="In2" valueReference="118" description="Link 2 COM inertia, in-plane normal In2 (&gt;= 0)" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0.0" start="0.524"/>
    <Float64 name="Ij2" valueReference="119" description="Link 2 COM inertia about the joint axis Ij2 (&gt;= 0)" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0.0" start="0.539"/>
    <Float64 name="Ia3" valueReference="120" description="Link 3 COM inertia along the link Ia3 (&gt;= 0)" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0.0" start="0.0125"/>
    <Float64 name="In3" valueReference="121" description="Link 3 COM inertia, in-plane normal In3 (&gt;= 0)" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0.0" start="0.066"/>
    <Float64 name="Ij3" valueReference="122" description="Link 3 COM inertia about the joint axis Ij3 (&gt;= 0)" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0.0" start="0.066"/>
    <Float64 name="g0" valueReference="123" description="Gravitational acceleration g0 (&gt;= 0)" causality="parameter" variability="fixed" initial="exact" unit="m/s2" min="0.0" start="9.81"/>
    <Float64 name="beta_e" valueReference="124" description="Effective bulk modulus of the oil beta_e (&gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="Pa" start="690000000.0"/>
    <Float64 name="Vt" valueReference="125" description="Total compressed volume Vt (&gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="m3" start="5e-5"/>
    <Float64 name="Kt" valueReference="126" description="Total leakage coefficient Kt (&gt;= 0)" causality="parameter" variability="fixed" initial="exact" unit="m3/(s.Pa)" min="0.0" start="1e-12"/>
    <Float64 name="Dm" valueReference="127" description="Motor displacement Dm (&gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="m3/rad" start="1.6e-6"/>
    <Float64 name="Jm" valueReference="128" description="Motor + gear inertia, motor side Jm (&gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" start="0.001"/>
    <Float64 name="Bm" valueReference="129" description="Viscous damping, motor side Bm (&gt;= 0)" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" min="0.0" start="0.003"/>
    <Float64 name="G" valueReference="130" description="Torsional spring G (&gt;= 0)" causality="parameter" variability="fixed" initial="exact" unit="N.m/rad" min="0.0" start="0.0"/>
    <Float64 name="Gn" valueReference="131" description="Cubic torsional spring Gn (&gt;= 0)" causality="parameter" variability="fixed" initial="exact" unit="N.m/rad3" min="0.0" start="0.0"/>
    <Float64 name="ng" valueReference="132" description="Inverse gear ratio ng (theta = ng theta_m) (&gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="1" start="0.1"/>
    <Float64 name="Cd" valueReference="133" description="Valve discharge coefficient Cd (&gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="1" start="0.61"/>
    <Float64 name="w" valueReference="134" description="Valve area gradient w (&gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.0024"/>
    <Float64 name="rho" valueReference="135" description="Oil density rho (&gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="kg/m3" start="870.0"/>
    <Float64 name="Ps" valueReference="136" description="Supply pressure Ps (&gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="Pa" start="21000000.0"/>
    <Float64 name="Kv" valueReference="137" description="Spool displacement per volt Kv (&gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="m/V" start="5e-5"/>
    <Float64 name="u_max" valueReference="138" description="Valve command limit u_max (&gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="V" start="10.0"/>
    <Float64 name="integrator.max_step" valueReference="150" description="Largest classical-RK4 sub-step; each doStep starts from ceil(h/max_step) equal sub-steps, refined where a stiffness bound or the embedded error estimate (fmi2SetupExperiment tolerance, default 1e-6) requires, and lands exactly on t+h" causality="parameter" variability="fixed" initial="exact" unit="s" start="0.0001"/>
    <Boolean name="limit_excursion" valueReference="401" description="True while joint i is outside its Table 1 angle or speed limit (reported, never clamped)" causality="output" variability="discrete">
      <Dimension start="3"/>
    </Boolean>
    <Boolean name="pressure_saturated" valueReference="404" description="True while joint i's load pressure has reached the supply pressure in the flow direction (valve flow clamped to zero)" causality="output" variability="discrete">
      <Dimension start="3"/>
    </Boolean>
    <Float64 name="event_indicators" valueReference="299" description="Model Exchange's event indicators, as fmi3GetEventIndicators returns them: a state event is where one changes sign" causality="local" variability="continuous">
      <Dimension start="15"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="11" dependencies="11"/>
    <Output valueReference="14" dependencies="14"/>
    <Output valueReference="17" dependencies="4 7 11 14 26"/>
    <Output valueReference="20" dependencies="11"/>
    <Output valueReference="23" dependencies="14"/>
    <Output valueReference="26" dependencies="26"/>
    <Output valueReference="29" dependencies="4 7 11 14 26"/>
    <Output valueReference="32" dependencies="11"/>
    <Output valueReference="35" dependencies="11 14"/>
    <Output valueReference="401" dependencies="11 14"/>
    <Output valueReference="404" dependencies="26"/>
    <ContinuousStateDerivative valueReference="14" dependencies="14"/>
    <ContinuousStateDerivative valueReference="17" dependencies="4 7 11 14 26"/>
    <ContinuousStateDerivative valueReference="38" dependencies="1 14 26"/>
    <InitialUnknown valueReference="11" dependencies="101 132"/>
    <InitialUnknown valueReference="14" dependencies=""/>
    <InitialUnknown valueReference="17" dependencies="4 7"/>
    <InitialUnknown valueReference="20" dependencies="101"/>
    <InitialUnknown valueReference="23" dependencies=""/>
    <InitialUnknown valueReference="26" dependencies="100 101 110 111 112 113 114 115 123 127 130 131 132"/>
    <InitialUnknown valueReference="29" dependencies="4 7 100 101 110 111 112 113 114 115 123"/>
    <InitialUnknown valueReference="32" dependencies="101 112 113"/>
    <InitialUnknown valueReference="35" dependencies=""/>
    <InitialUnknown valueReference="38" dependencies="1 100 101 110 111 112 113 114 115 123 124 125 126 127 130 131 132 133 134 135 136 137"/>
    <InitialUnknown valueReference="401" dependencies="101"/>
    <InitialUnknown valueReference="404" dependencies="1 100 101 110 111 112 113 114 115 123 127 130 131 132 136"/>
    <EventIndicator valueReference="299"/>
  </ModelStructure>
</fmiModelDescription>
