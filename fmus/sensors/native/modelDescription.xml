<?xml version='1.0' encoding='UTF-8'?>
<fmiModelDescription fmiVersion="2.0" modelName="SensorsNative" guid="{cd204f94-0e95-5615-8423-5857ca0c9078}" generationTool="hand-written C (deburr fmus/sensors/native)" variableNamingConvention="structured" author="deburr developers" license="MIT" version="0.1.0" description="Measurement chain of the deburring cell, C implementation: strain gauges to modal coordinates, joint encoders behind the gears, force sensor; sampled at T.">
  <CoSimulation modelIdentifier="SensorsNative" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false">
    <SourceFiles>
      <File name="model.c" />
      <File name="noise.c" />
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
    <Unit name="N.m2">
      <BaseUnit kg="1" m="3" s="-2" />
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1" />
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2" />
    </Unit>
    <Unit name="kg/m">
      <BaseUnit kg="1" m="-1" />
    </Unit>
    <Unit name="m">
      <BaseUnit m="1" />
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1" />
    </Unit>
    <Unit name="rad/s">
      <BaseUnit rad="1" s="-1" />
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
    <ScalarVariable name="T" valueReference="0" description="sample period of the measurement (the controller's T) [source: paper section 4: the control law sampled at 300 Hz]" causality="parameter" variability="fixed">
      <Real start="0.0033333333333333335" unit="s" />
    </ScalarVariable>
    <ScalarVariable name="seed" valueReference="1" description="seed of every noise source (the same seed: the same noise) [source: chosen]" causality="parameter" variability="fixed">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="noise" valueReference="2" description="1: gauge and force-sensor noise on; 0: off [source: ablation switch (readme: imperfections); default on]" causality="parameter" variability="fixed">
      <Real start="1.0" />
    </ScalarVariable>
    <ScalarVariable name="quantization" valueReference="3" description="1: encoder quantization on; 0: exact joint angles [source: ablation switch (readme: imperfections); default on]" causality="parameter" variability="fixed">
      <Real start="1.0" />
    </ScalarVariable>
    <ScalarVariable name="force_filter" valueReference="4" description="1: the force sensor's first-order low-pass on; 0: off [source: ablation switch (readme: imperfections); default on]" causality="parameter" variability="fixed">
      <Real start="1.0" />
    </ScalarVariable>
    <ScalarVariable name="stamped" valueReference="5" description="1: a sample whose force signals (stamp t_s, the time of the tool state they describe) are older than the sample instant is refused (a Jacobi-type host: readme, hosts); 0: no check [source: chosen: the sensed cell's loop does not tolerate the extra exchange of delay (readme, hosts)]" causality="parameter" variability="fixed">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="sigma_eps" valueReference="6" description="strain noise of each gauge channel, 1 sigma [source: TI INA125 datasheet (SBOS060): 38 nV/sqrt(Hz) RTI; quarter bridge, gauge factor 2.0, 5 V excitation, first-order 150 Hz anti-alias band: e_n sqrt(pi/2 f) / (V_ex GF / 4)]" causality="parameter" variability="fixed">
      <Real start="2.3331848941179939e-07" />
    </ScalarVariable>
    <ScalarVariable name="f_c_modal" valueReference="7" description="cut-off of the first-order low-pass of the modal rates (backward difference of q_f) [source: chosen (readme: rate filters)]" causality="parameter" variability="fixed">
      <Real start="10.0" unit="Hz" />
    </ScalarVariable>
    <ScalarVariable name="counts_per_rev" valueReference="8" description="encoder lines per motor revolution [source: Avago/HP HEDS-5500 datasheet: 500 counts per revolution on the motor shaft]" causality="parameter" variability="fixed">
      <Real start="500.0" />
    </ScalarVariable>
    <ScalarVariable name="decoding" valueReference="9" description="quadrature decoding factor (x4: both edges of both channels) [source: Avago/HP HEDS-5500 datasheet: 500 counts per revolution on the motor shaft, x4 decoding]" causality="parameter" variability="fixed">
      <Real start="4.0" />
    </ScalarVariable>
    <ScalarVariable name="gear_1" valueReference="10" description="gear ratio of joint 1 (motor turns per joint turn) [source: paper section 4: D.C. motor with ratio 128:1]" causality="parameter" variability="fixed">
      <Real start="128.0" />
    </ScalarVariable>
    <ScalarVariable name="gear_2" valueReference="11" description="gear ratio of joint 2 [source: paper section 4: D.C. brushless motor, gear ratio 100:1]" causality="parameter" variability="fixed">
      <Real start="100.0" />
    </ScalarVariable>
    <ScalarVariable name="f_c_joint" valueReference="12" description="cut-off of the first-order low-pass of the joint rates (backward difference of the encoder angle) [source: chosen (readme: rate filters)]" causality="parameter" variability="fixed">
      <Real start="100.0" unit="Hz" />
    </ScalarVariable>
    <ScalarVariable name="sigma_force" valueReference="13" description="force-sensor noise of each component, 1 sigma [source: ATI Nano17 (SI-12-0.12) datasheet: Fx, Fy resolution 1/320 N (taken as 1 sigma)]" causality="parameter" variability="fixed">
      <Real start="0.003125" unit="N" />
    </ScalarVariable>
    <ScalarVariable name="f_c_force" valueReference="14" description="cut-off of the force sensor's first-order low-pass (its anti-alias filter) [source: chosen: below the 150 Hz Nyquist frequency of 300 Hz]" causality="parameter" variability="fixed">
      <Real start="100.0" unit="Hz" />
    </ScalarVariable>
    <ScalarVariable name="offset_lambda" valueReference="15" description="offset of the normal force reading [source: chosen: the sensor tared before the cut]" causality="parameter" variability="fixed">
      <Real start="0.0" unit="N" />
    </ScalarVariable>
    <ScalarVariable name="offset_f_t" valueReference="16" description="offset of the cutting force reading [source: chosen: the sensor tared before the cut]" causality="parameter" variability="fixed">
      <Real start="0.0" unit="N" />
    </ScalarVariable>
    <ScalarVariable name="l1" valueReference="17" description="length of link 1 [source: the plant's default (fmus/plant/params.py): the calibration of the gauges]" causality="parameter" variability="fixed">
      <Real start="0.6" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="l2" valueReference="18" description="length of link 2 [source: the plant's default (fmus/plant/params.py): the calibration of the gauges]" causality="parameter" variability="fixed">
      <Real start="0.6" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="rho1" valueReference="19" description="linear mass density of link 1 [source: the plant's default (fmus/plant/params.py): the calibration of the gauges]" causality="parameter" variability="fixed">
      <Real start="1.35" unit="kg/m" />
    </ScalarVariable>
    <ScalarVariable name="rho2" valueReference="20" description="linear mass density of link 2 [source: the plant's default (fmus/plant/params.py): the calibration of the gauges]" causality="parameter" variability="fixed">
      <Real start="0.864" unit="kg/m" />
    </ScalarVariable>
    <ScalarVariable name="EI1" valueReference="21" description="flexural rigidity of link 1 [source: the plant's default (fmus/plant/params.py): the calibration of the gauges]" causality="parameter" variability="fixed">
      <Real start="287.08333333333337" unit="N.m2" />
    </ScalarVariable>
    <ScalarVariable name="EI2" valueReference="22" description="flexural rigidity of link 2 [source: the plant's default (fmus/plant/params.py): the calibration of the gauges]" causality="parameter" variability="fixed">
      <Real start="117.58933333333334" unit="N.m2" />
    </ScalarVariable>
    <ScalarVariable name="m_h2" valueReference="23" description="mass of hub 2 (elbow drive), at the tip of link 1 [source: the plant's default (fmus/plant/params.py): the calibration of the gauges]" causality="parameter" variability="fixed">
      <Real start="1.3" unit="kg" />
    </ScalarVariable>
    <ScalarVariable name="J_h2" valueReference="24" description="inertia of hub 2, rotating with link 2's root frame [source: the plant's default (fmus/plant/params.py): the calibration of the gauges]" causality="parameter" variability="fixed">
      <Real start="0.001" unit="kg.m2" />
    </ScalarVariable>
    <ScalarVariable name="m_p" valueReference="25" description="payload (tool) mass at the tip of link 2 [source: the plant's default (fmus/plant/params.py): the calibration of the gauges]" causality="parameter" variability="fixed">
      <Real start="0.5" unit="kg" />
    </ScalarVariable>
    <ScalarVariable name="J_p" valueReference="26" description="payload (tool) inertia about the tip of link 2 [source: the plant's default (fmus/plant/params.py): the calibration of the gauges]" causality="parameter" variability="fixed">
      <Real start="0.0002" unit="kg.m2" />
    </ScalarVariable>
    <ScalarVariable name="thick1" valueReference="27" description="thickness of link 1 in the bending plane (for strain) [source: the plant's default (fmus/plant/params.py): the calibration of the gauges]" causality="parameter" variability="fixed">
      <Real start="0.01" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="thick2" valueReference="28" description="thickness of link 2 in the bending plane (for strain) [source: the plant's default (fmus/plant/params.py): the calibration of the gauges]" causality="parameter" variability="fixed">
      <Real start="0.008" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="x_g_1" valueReference="29" description="strain gauge 1 on link 1: distance from joint 1 [source: the plant's default (fmus/plant/params.py): the calibration of the gauges]" causality="parameter" variability="fixed">
      <Real start="0.13" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="x_g_2" valueReference="30" description="strain gauge 2 on link 1: distance from joint 1 [source: the plant's default (fmus/plant/params.py): the calibration of the gauges]" causality="parameter" variability="fixed">
      <Real start="0.46" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="x_g_3" valueReference="31" description="strain gauge 3 on link 2: distance from joint 2 [source: the plant's default (fmus/plant/params.py): the calibration of the gauges]" causality="parameter" variability="fixed">
      <Real start="0.1" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="x_g_4" valueReference="32" description="strain gauge 4 on link 2: distance from joint 2 [source: the plant's default (fmus/plant/params.py): the calibration of the gauges]" causality="parameter" variability="fixed">
      <Real start="0.37" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="eps[1]" valueReference="33" description="surface bending strain at the plant's gauges (Plant.eps)" causality="input" variability="discrete">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="eps[2]" valueReference="34" description="surface bending strain at the plant's gauges (Plant.eps)" causality="input" variability="discrete">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="eps[3]" valueReference="35" description="surface bending strain at the plant's gauges (Plant.eps)" causality="input" variability="discrete">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="eps[4]" valueReference="36" description="surface bending strain at the plant's gauges (Plant.eps)" causality="input" variability="discrete">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="q_r_true[1]" valueReference="37" description="joint angles of the arm (Plant.q_r)" causality="input" variability="discrete">
      <Real start="-0.8730586630652782" unit="rad" />
    </ScalarVariable>
    <ScalarVariable name="q_r_true[2]" valueReference="38" description="joint angles of the arm (Plant.q_r)" causality="input" variability="discrete">
      <Real start="1.5584349008718834" unit="rad" />
    </ScalarVariable>
    <ScalarVariable name="lambda_true" valueReference="39" description="normal contact force on the tool (Process.lambda)" causality="input" variability="discrete">
      <Real start="0.0" unit="N" />
    </ScalarVariable>
    <ScalarVariable name="f_t_true" valueReference="40" description="cutting force on the tool (Process.f_t)" causality="input" variability="discrete">
      <Real start="0.0" unit="N" />
    </ScalarVariable>
    <ScalarVariable name="q_r[1]" valueReference="41" description="joint angles from the encoders (quantized)" causality="output" variability="discrete">
      <Real unit="rad" />
    </ScalarVariable>
    <ScalarVariable name="q_r[2]" valueReference="42" description="joint angles from the encoders (quantized)" causality="output" variability="discrete">
      <Real unit="rad" />
    </ScalarVariable>
    <ScalarVariable name="dq_r[1]" valueReference="43" description="joint rates: filtered backward difference of q_r" causality="output" variability="discrete">
      <Real unit="rad/s" />
    </ScalarVariable>
    <ScalarVariable name="dq_r[2]" valueReference="44" description="joint rates: filtered backward difference of q_r" causality="output" variability="discrete">
      <Real unit="rad/s" />
    </ScalarVariable>
    <ScalarVariable name="q_f[1]" valueReference="45" description="modal coordinates from the strain gauges, in m.kg^(1/2)" causality="output" variability="discrete">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="q_f[2]" valueReference="46" description="modal coordinates from the strain gauges, in m.kg^(1/2)" causality="output" variability="discrete">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="q_f[3]" valueReference="47" description="modal coordinates from the strain gauges, in m.kg^(1/2)" causality="output" variability="discrete">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="q_f[4]" valueReference="48" description="modal coordinates from the strain gauges, in m.kg^(1/2)" causality="output" variability="discrete">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="dq_f[1]" valueReference="49" description="modal rates: filtered backward difference of q_f, in m.kg^(1/2)/s" causality="output" variability="discrete">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="dq_f[2]" valueReference="50" description="modal rates: filtered backward difference of q_f, in m.kg^(1/2)/s" causality="output" variability="discrete">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="dq_f[3]" valueReference="51" description="modal rates: filtered backward difference of q_f, in m.kg^(1/2)/s" causality="output" variability="discrete">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="dq_f[4]" valueReference="52" description="modal rates: filtered backward difference of q_f, in m.kg^(1/2)/s" causality="output" variability="discrete">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="lambda" valueReference="53" description="normal contact force from the force sensor" causality="output" variability="discrete">
      <Real unit="N" />
    </ScalarVariable>
    <ScalarVariable name="f_t" valueReference="54" description="cutting force from the force sensor" causality="output" variability="discrete">
      <Real unit="N" />
    </ScalarVariable>
    <ScalarVariable name="t_s" valueReference="55" description="time of the tool state lambda_true, f_t_true describe (the process's t_s; used with stamped = 1)" causality="input" variability="discrete">
      <Real start="0.0" unit="s" />
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="42" dependencies="34 35 36 37 38 39 40 41 56" />
      <Unknown index="43" dependencies="34 35 36 37 38 39 40 41 56" />
      <Unknown index="44" dependencies="34 35 36 37 38 39 40 41 56" />
      <Unknown index="45" dependencies="34 35 36 37 38 39 40 41 56" />
      <Unknown index="46" dependencies="34 35 36 37 38 39 40 41 56" />
      <Unknown index="47" dependencies="34 35 36 37 38 39 40 41 56" />
      <Unknown index="48" dependencies="34 35 36 37 38 39 40 41 56" />
      <Unknown index="49" dependencies="34 35 36 37 38 39 40 41 56" />
      <Unknown index="50" dependencies="34 35 36 37 38 39 40 41 56" />
      <Unknown index="51" dependencies="34 35 36 37 38 39 40 41 56" />
      <Unknown index="52" dependencies="34 35 36 37 38 39 40 41 56" />
      <Unknown index="53" dependencies="34 35 36 37 38 39 40 41 56" />
      <Unknown index="54" dependencies="34 35 36 37 38 39 40 41 56" />
      <Unknown index="55" dependencies="34 35 36 37 38 39 40 41 56" />
    </Outputs>
    <InitialUnknowns>
      <Unknown index="42" />
      <Unknown index="43" />
      <Unknown index="44" />
      <Unknown index="45" />
      <Unknown index="46" />
      <Unknown index="47" />
      <Unknown index="48" />
      <Unknown index="49" />
      <Unknown index="50" />
      <Unknown index="51" />
      <Unknown index="52" />
      <Unknown index="53" />
      <Unknown index="54" />
      <Unknown index="55" />
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
