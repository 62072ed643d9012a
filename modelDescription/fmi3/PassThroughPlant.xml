<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="PassThroughPlant" instantiationToken="{86c5d9cc-847a-ab0f-21fa-8f9df6c3534c}" description="Benchmark floor: a trivial pass-through with the HydraulicManipulator's inputs, outputs and payload parameter (same names, value references and types). doStep copies the held inputs u[i] into every Real output of joint i; the Boolean outputs stay false. It does no physics: a master driving it measures the importer's own cost per call." author="hydro-pismc" version="0.1.0" copyright="Copyright 2026 hydro-pismc" license="MIT OR Apache-2.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="PassThroughPlant" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: always reported"/>
    <Category name="logStatusWarning" description="Warnings (the pass-through issues none)"/>
    <Category name="logStatusDiscard" description="Declined requests (fmi2Discard): a step or a status query the FMU cannot answer to its accuracy"/>
    <Category name="logEvents" description="Events (the pass-through issues none)"/>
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
    <Float64 name="omega_m" valueReference="14" description="Motor speed dtheta_m/dt (paper state X, 2nd entry), joint i" causality="output" variability="continuous" unit="rad/s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="alpha_m" valueReference="17" description="Motor acceleration d2theta_m/dt2 (paper state X, 3rd entry), joint i" causality="output" variability="continuous" unit="rad/s2">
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
    <Float64 name="payload" valueReference="100" description="Payload (accepted and ignored: the pass-through does no physics)" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0.0" max="10.0" start="0.0"/>
    <Boolean name="limit_excursion" valueReference="401" description="True while joint i is outside its Table 1 angle or speed limit (reported, never clamped)" causality="output" variability="discrete">
      <Dimension start="3"/>
    </Boolean>
    <Boolean name="pressure_saturated" valueReference="404" description="True while joint i's load pressure has reached the supply pressure in the flow direction (valve flow clamped to zero)" causality="output" variability="discrete">
      <Dimension start="3"/>
    </Boolean>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="14" dependencies=""/>
    <Output valueReference="17" dependencies=""/>
    <Output valueReference="20" dependencies=""/>
    <Output valueReference="23" dependencies=""/>
    <Output valueReference="26" dependencies=""/>
    <Output valueReference="29" dependencies=""/>
    <Output valueReference="32" dependencies=""/>
    <Output valueReference="35" dependencies=""/>
    <Output valueReference="401" dependencies=""/>
    <Output valueReference="404" dependencies=""/>
    <InitialUnknown valueReference="11" dependencies=""/>
    <InitialUnknown valueReference="14" dependencies=""/>
    <InitialUnknown valueReference="17" dependencies=""/>
    <InitialUnknown valueReference="20" dependencies=""/>
    <InitialUnknown valueReference="23" dependencies=""/>
    <InitialUnknown valueReference="26" dependencies=""/>
    <InitialUnknown valueReference="29" dependencies=""/>
    <InitialUnknown valueReference="32" dependencies=""/>
    <InitialUnknown valueReference="35" dependencies=""/>
    <InitialUnknown valueReference="401" dependencies=""/>
    <InitialUnknown valueReference="404" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
