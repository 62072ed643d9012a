<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="PassThroughController" guid="{744e085c-8d92-8104-41be-466fb4a0ad66}" description="Benchmark floor: a trivial pass-through with the PismcController's inputs, outputs and the law and u_max parameters (same names, value references and types). doStep copies the inputs theta_m[i], omega_m[i], alpha_m[i] into u[i], sigma[i], theta_d[i] and theta_m[i] into e[i]. It does no control: a master driving it measures the importer's own cost per call." author="hydro-pismc" version="0.1.0" copyright="Copyright 2026 hydro-pismc" license="MIT OR Apache-2.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="PassThroughController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Unit name="rad/s3">
      <BaseUnit rad="1" s="-3"/>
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
    <ScalarVariable name="law" valueReference="301" causality="parameter" variability="fixed" initial="exact" description="Control law (accepted and ignored: the pass-through does no control): 1 = pismc_continuous (PISMC with the continuous switching function (25)), 2 = pismc_sign (PISMC with the sign function), 3 = ijc (the Independent Joint Control baseline, eq. 26)">
      <Integer min="1" max="3" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="u_max" valueReference="158" causality="parameter" variability="fixed" initial="exact" description="Valve command limit u_max (read by the master; unused)">
      <Real unit="V" start="10.0"/>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
