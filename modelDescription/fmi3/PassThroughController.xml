<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="PassThroughController" instantiationToken="{1c7ea839-abb3-7f1a-7778-2c2780191aeb}" description="Benchmark floor: a trivial pass-through with the PismcController's inputs, outputs and the law and u_max parameters (same names, value references and types). doStep copies the inputs theta_m[i], omega_m[i], alpha_m[i] into u[i], sigma[i], theta_d[i] and theta_m[i] into e[i]. It does no control: a master driving it measures the importer's own cost per call." author="hydro-pismc" version="0.1.0" copyright="Copyright 2026 hydro-pismc" license="MIT OR Apache-2.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="PassThroughController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Unit name="s">
      <BaseUnit s="1"/>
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
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="theta_m" valueReference="1" description="Motor angle theta_m (plant output), joint i; sampled at the start of each doStep" causality="input" variability="continuous" unit="rad" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="omega_m" valueReference="4" description="Motor speed (plant output), joint i; sampled at the start of each doStep" causality="input" variability="continuous" unit="rad/s" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="alpha_m" valueReference="7" description="Motor acceleration (plant output), joint i; sampled at the start of each doStep" causality="input" variability="continuous" unit="rad/s2" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="theta_ref" valueReference="10" description="External desired link angle, joint i (used when external_reference is true)" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="omega_ref" valueReference="13" description="External desired link speed, joint i (used when external_reference is true)" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="alpha_ref" valueReference="16" description="External desired link acceleration, joint i (used when external_reference is true)" causality="input" variability="continuous" unit="rad/s2" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="jerk_ref" valueReference="19" description="External desired link jerk, joint i (used when external_reference is true)" causality="input" variability="continuous" unit="rad/s3" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="u" valueReference="31" description="Servo-valve command, held over [t_k, t_k+h], joint i" causality="output" variability="discrete" unit="V">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="sigma" valueReference="34" description="Sliding variable sigma = C Z - xi at t_k (zero under IJC), joint i" causality="output" variability="discrete" unit="V">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="theta_d" valueReference="37" description="Desired link angle at t_k, joint i" causality="output" variability="discrete" unit="rad" displayUnit="deg">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="e" valueReference="40" description="Link tracking error theta - theta_d at t_k, joint i" causality="output" variability="discrete" unit="rad" displayUnit="deg">
      <Dimension start="3"/>
    </Float64>
    <Int32 name="law" valueReference="301" description="Control law (accepted and ignored: the pass-through does no control): 1 = pismc_continuous (PISMC with the continuous switching function (25)), 2 = pismc_sign (PISMC with the sign function), 3 = ijc (the Independent Joint Control baseline, eq. 26)" causality="parameter" variability="fixed" initial="exact" min="1" max="3" start="1"/>
    <Float64 name="u_max" valueReference="158" description="Valve command limit u_max (read by the master; unused)" causality="parameter" variability="fixed" initial="exact" unit="V" start="10.0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="31" dependencies=""/>
    <Output valueReference="34" dependencies=""/>
    <Output valueReference="37" dependencies=""/>
    <Output valueReference="40" dependencies=""/>
    <InitialUnknown valueReference="31" dependencies=""/>
    <InitialUnknown valueReference="34" dependencies=""/>
    <InitialUnknown valueReference="37" dependencies=""/>
    <InitialUnknown valueReference="40" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
