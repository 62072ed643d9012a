<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="PassThroughPlant" guid="{a3ff6048-3195-c8b0-a70e-fe9f1cc0eb1f}" description="Benchmark floor: a trivial pass-through with the HydraulicManipulator's inputs, outputs and payload parameter (same names, value references and types). doStep copies the held inputs u[i] into every Real output of joint i; the Boolean outputs stay false. It does no physics: a master driving it measures the importer's own cost per call." author="hydro-pismc" version="0.1.0" copyright="Copyright 2026 hydro-pismc" license="MIT OR Apache-2.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="PassThroughPlant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega_m[2]" valueReference="15" causality="output" variability="continuous" description="Motor speed dtheta_m/dt (paper state X, 2nd entry), joint 2">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="omega_m[3]" valueReference="16" causality="output" variability="continuous" description="Motor speed dtheta_m/dt (paper state X, 2nd entry), joint 3">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_m[1]" valueReference="17" causality="output" variability="continuous" description="Motor acceleration d2theta_m/dt2 (paper state X, 3rd entry), joint 1">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_m[2]" valueReference="18" causality="output" variability="continuous" description="Motor acceleration d2theta_m/dt2 (paper state X, 3rd entry), joint 2">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_m[3]" valueReference="19" causality="output" variability="continuous" description="Motor acceleration d2theta_m/dt2 (paper state X, 3rd entry), joint 3">
      <Real unit="rad/s2"/>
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
    <ScalarVariable name="payload" valueReference="100" causality="parameter" variability="fixed" initial="exact" description="Payload (accepted and ignored: the pass-through does no physics)">
      <Real unit="kg" min="0.0" max="10.0" start="0.0"/>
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
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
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
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
