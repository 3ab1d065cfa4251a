<?xml version='1.0' encoding='UTF-8'?>
<fmiModelDescription fmiVersion="2.0" modelName="TrajectoryNative" guid="{7deef6db-96f7-450a-b1cf-01677e019709}" generationTool="hand-written C (deburr fmus/trajectory/native)" variableNamingConvention="structured" author="deburr developers" license="MIT" version="0.1.0" description="On-line cutting trajectory modification, C implementation (Lin &amp; Fu eq. 4-5, Remark 1), sampled at T.">
  <CoSimulation modelIdentifier="TrajectoryNative" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false">
    <SourceFiles>
      <File name="model.c" />
      <File name="fmi2.c" />
      <File name="params.c" />
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="Hz">
      <BaseUnit s="-1" />
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2" />
    </Unit>
    <Unit name="m">
      <BaseUnit m="1" />
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1" />
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2" />
    </Unit>
    <Unit name="s">
      <BaseUnit s="1" />
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Log messages with fmi2Warning status." />
    <Category name="logStatusDiscard" description="Log messages with fmi2Discard status." />
    <Category name="logStatusError" description="Log messages with fmi2Error status." />
    <Category name="logStatusFatal" description="Log messages with fmi2Fatal status." />
    <Category name="logAll" description="Log all messages." />
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="1.0" stepSize="0.0033333333333333335" />
  <ModelVariables>
    <ScalarVariable name="f_td" valueReference="0" description="desired tangential cutting force [source: paper section 4 (simulation): f_td = 0.5 N]" causality="parameter" variability="fixed">
      <Real start="0.5" unit="N" />
    </ScalarVariable>
    <ScalarVariable name="b3" valueReference="1" description="threshold force b3 of eq. 3 (known to the trajectory law) [source: same value as the process parameter b3]" causality="parameter" variability="fixed">
      <Real start="0.1" unit="N" />
    </ScalarVariable>
    <ScalarVariable name="v0" valueReference="2" description="default feed rate of eq. 4 (when f_t - b3 &lt;= v_e) [source: chosen: the slowest burr-section feed of the process defaults (5 mm/s)]" causality="parameter" variability="fixed">
      <Real start="0.005" unit="m/s" />
    </ScalarVariable>
    <ScalarVariable name="v_e" valueReference="3" description="offset v_e &gt; 0 of eq. 4: the force-adaptive branch needs f_t - b3 &gt; v_e [source: chosen: 5 % of f_td - b3 (detects feeds &gt;= 1 mm/s at b1 = 20)]" causality="parameter" variability="fixed">
      <Real start="0.02" unit="N" />
    </ScalarVariable>
    <ScalarVariable name="T" valueReference="4" description="sample period [source: paper section 4: sampling rate 300 Hz]" causality="parameter" variability="fixed">
      <Real start="0.0033333333333333335" unit="s" />
    </ScalarVariable>
    <ScalarVariable name="pe_amp" valueReference="5" description="amplitude alpha of the persistently exciting term (Remark 1); 0 = off [source: default off; e.g. 1e-4 m (its speed 2 pi f a must stay below the feed)]" causality="parameter" variability="fixed">
      <Real start="0.0" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="pe_freq" valueReference="6" description="frequency of the persistently exciting term [source: chosen: well below the 300 Hz sampling]" causality="parameter" variability="fixed">
      <Real start="2.0" unit="Hz" />
    </ScalarVariable>
    <ScalarVariable name="r_t0" valueReference="7" description="r_td reported before the first sample (initialization) [source: chosen: the tool start of the default scenario]" causality="parameter" variability="fixed">
      <Real start="-0.08" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="modify" valueReference="8" description="1 = on-line modification (eq. 4); 0 = constant feed v0 (ablation) [source: paper eq. 4]" causality="parameter" variability="fixed">
      <Real start="1.0" />
    </ScalarVariable>
    <ScalarVariable name="input_age" valueReference="9" description="age of the inputs r_t, dr_t, f_t at a sample (&lt;= T): eq. 4 anchors on r_t + input_age dr_td; 0 where the host passes the process outputs of the sample instant (Gauss-Seidel), the process's communication step in a Jacobi-type host (e.g. libcosim) [source: 0: eq. 4 as published (readme: hosts that pass on old inputs)]" causality="parameter" variability="fixed">
      <Real start="0.0" unit="s" />
    </ScalarVariable>
    <ScalarVariable name="stamped" valueReference="10" description="1: the inputs' age at a sample is the sample instant less their stamp t_s (any host's coupling order); 0: input_age [source: 0: eq. 4 as published (readme: hosts that pass on old inputs)]" causality="parameter" variability="fixed">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="v_max" valueReference="11" description="largest feed the hold commands, abs(dr_td) &lt;= v_max (the end of eq. 5's interval moved back to it) [source: chosen: 5x the fastest feed of the paper's burr sections (20 mm/s at b1 = 20 N.s/m), 2.5x the fastest transient of the shipped scenarios (40 mm/s); readme: bounds]" causality="parameter" variability="fixed">
      <Real start="0.1" unit="m/s" />
    </ScalarVariable>
    <ScalarVariable name="e_max" valueReference="12" description="largest lead or lag of the tool on its reference that eq. 4 anchors on, abs(r_t - r_td) &lt;= e_max at a sample [source: chosen: 4.5x the largest of the shipped scenarios (0.111 mm, the Jacobi start); readme: bounds]" causality="parameter" variability="fixed">
      <Real start="0.0005" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="r_t_end" valueReference="13" description="r_t where the cut ends: the hold brings the tool to rest there and holds it (readme: the end of the cut) [source: chosen: the end of the paper edge's burr profile (process defaults: burr on -0.1 m &lt;= r_t &lt; 0.1 m)]" causality="parameter" variability="fixed">
      <Real start="0.1" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="a_stop" valueReference="14" description="deceleration of the feed before r_t_end [source: chosen: from the fastest burr-section feed (20 mm/s) to rest within 4 mm and 0.4 s, slow for the tangential loop (K_r = 20 1/s)]" causality="parameter" variability="fixed">
      <Real start="0.05" unit="m/s2" />
    </ScalarVariable>
    <ScalarVariable name="tau_stop" valueReference="15" description="time constant of the last approach to r_t_end: the feed there about the distance left / tau_stop [source: chosen: 30 periods T, slow for the tangential loop (K_r = 20 1/s); readme: the end of the cut]" causality="parameter" variability="fixed">
      <Real start="0.1" unit="s" />
    </ScalarVariable>
    <ScalarVariable name="r_t" valueReference="16" description="measured tangential tool position along the edge (process output r_t)" causality="input" variability="discrete">
      <Real start="-0.08000000000000002" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="dr_t" valueReference="17" description="measured tangential tool velocity (process output dr_t)" causality="input" variability="discrete">
      <Real start="0.0" unit="m/s" />
    </ScalarVariable>
    <ScalarVariable name="f_t" valueReference="18" description="measured tangential cutting force (process output f_t)" causality="input" variability="discrete">
      <Real start="0.0" unit="N" />
    </ScalarVariable>
    <ScalarVariable name="t_s" valueReference="19" description="time of the tool state r_t, dr_t, f_t describe (process output t_s; used with stamped = 1)" causality="input" variability="discrete">
      <Real start="0.0" unit="s" />
    </ScalarVariable>
    <ScalarVariable name="r_td" valueReference="20" description="desired tangential position r_td' = r_td + PE term (eq. 5, Remark 1)" causality="output" variability="continuous">
      <Real unit="m" />
    </ScalarVariable>
    <ScalarVariable name="dr_td" valueReference="21" description="desired tangential velocity: slope of the hold + PE term" causality="output" variability="continuous">
      <Real unit="m/s" />
    </ScalarVariable>
    <ScalarVariable name="ddr_td" valueReference="22" description="desired tangential acceleration: 0 inside a hold interval + PE term (the slope jumps at the samples are not output)" causality="output" variability="continuous">
      <Real unit="m/s2" />
    </ScalarVariable>
    <ScalarVariable name="r_tc" valueReference="23" description="position command of the last sample, eq. 4" causality="output" variability="discrete">
      <Real unit="m" />
    </ScalarVariable>
    <ScalarVariable name="v_c" valueReference="24" description="commanded feed (r_tc(kT) - r_t(kT)) / T of the last sample" causality="output" variability="discrete">
      <Real unit="m/s" />
    </ScalarVariable>
    <ScalarVariable name="adapting" valueReference="25" description="1 if the last sample used the force-adaptive branch of eq. 4, else 0" causality="output" variability="discrete">
      <Real />
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="21" dependencies="" />
      <Unknown index="22" dependencies="" />
      <Unknown index="23" dependencies="" />
      <Unknown index="24" dependencies="" />
      <Unknown index="25" dependencies="" />
      <Unknown index="26" dependencies="" />
    </Outputs>
    <InitialUnknowns>
      <Unknown index="21" />
      <Unknown index="22" />
      <Unknown index="23" />
      <Unknown index="24" />
      <Unknown index="25" />
      <Unknown index="26" />
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
