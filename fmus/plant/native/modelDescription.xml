<?xml version='1.0' encoding='UTF-8'?>
<fmiModelDescription fmiVersion="2.0" modelName="PlantNative" guid="{ca861d26-8387-5cbe-b1c3-4aac72465deb}" generationTool="hand-written C (deburr fmus/plant/native)" variableNamingConvention="structured" author="deburr developers" license="MIT" version="0.1.0" description="Two-link planar flexible manipulator, assumed modes, Lagrangian closed form, C implementation (Lin &amp; Fu eq. 6-12; De Luca &amp; Siciliano 1991).">
  <CoSimulation modelIdentifier="PlantNative" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false">
    <SourceFiles>
      <File name="model.c" />
      <File name="dynamics.c" />
      <File name="setup.c" />
      <File name="gauges.c" />
      <File name="twolink.c" />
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
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2" />
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1" />
    </Unit>
    <Unit name="N.m2">
      <BaseUnit kg="1" m="3" s="-2" />
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1" />
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2" />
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
    <Unit name="m/s">
      <BaseUnit m="1" s="-1" />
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
    <ScalarVariable name="l1" valueReference="0" description="length of link 1 [source: chosen: l1 = l2 = 0.6 m, reach 1.2 m (edges x1 = 0.85 and 0.96 m reachable bent)]" causality="parameter" variability="fixed">
      <Real start="0.6" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="l2" valueReference="1" description="length of link 2 [source: chosen: l1 = l2 = 0.6 m, reach 1.2 m (edges x1 = 0.85 and 0.96 m reachable bent)]" causality="parameter" variability="fixed">
      <Real start="0.6" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="rho1" valueReference="2" description="linear mass density of link 1 [source: aluminium 6061-T6 handbook data (ASM Handbook vol. 2): E = 68.9 GPa, 2700 kg/m3; 50 x 10 mm strip (chosen)]" causality="parameter" variability="fixed">
      <Real start="1.35" unit="kg/m" />
    </ScalarVariable>
    <ScalarVariable name="rho2" valueReference="3" description="linear mass density of link 2 [source: aluminium 6061-T6 handbook data (ASM Handbook vol. 2): E = 68.9 GPa, 2700 kg/m3; 40 x 8 mm strip (chosen)]" causality="parameter" variability="fixed">
      <Real start="0.864" unit="kg/m" />
    </ScalarVariable>
    <ScalarVariable name="EI1" valueReference="4" description="flexural rigidity of link 1 [source: aluminium 6061-T6 handbook data (ASM Handbook vol. 2): E = 68.9 GPa, 2700 kg/m3; 50 x 10 mm strip, in-plane I = b h^3/12]" causality="parameter" variability="fixed">
      <Real start="287.08333333333337" unit="N.m2" />
    </ScalarVariable>
    <ScalarVariable name="EI2" valueReference="5" description="flexural rigidity of link 2 [source: aluminium 6061-T6 handbook data (ASM Handbook vol. 2): E = 68.9 GPa, 2700 kg/m3; 40 x 8 mm strip, in-plane I = b h^3/12]" causality="parameter" variability="fixed">
      <Real start="117.58933333333334" unit="N.m2" />
    </ScalarVariable>
    <ScalarVariable name="m_h2" valueReference="6" description="mass of hub 2 (elbow drive), at the tip of link 1 [source: 0.95 kg motor (Njeri, Sasaki &amp; Matsushita, ROBOMECH J. 5:28 (2018), Table 2: servo T511-012EL8 rotor 3.7e-5 kg m2, mass 0.95 kg; harmonic drive CSF-17-100 7.9e-6 kg m2) + 0.35 kg gear and clamps (chosen)]" causality="parameter" variability="fixed">
      <Real start="1.3" unit="kg" />
    </ScalarVariable>
    <ScalarVariable name="J_h1" valueReference="7" description="inertia of hub 1, rotating with link 1's root frame [source: chosen: 0.3 kg clamp at 40 mm radius]" causality="parameter" variability="fixed">
      <Real start="0.00025" unit="kg.m2" />
    </ScalarVariable>
    <ScalarVariable name="J_h2" valueReference="8" description="inertia of hub 2, rotating with link 2's root frame [source: chosen: 1.3 kg drive and clamp, radius 40 mm, m r^2/2]" causality="parameter" variability="fixed">
      <Real start="0.001" unit="kg.m2" />
    </ScalarVariable>
    <ScalarVariable name="m_p" valueReference="9" description="payload (tool) mass at the tip of link 2 [source: chosen: small spindle with grinding wheel]" causality="parameter" variability="fixed">
      <Real start="0.5" unit="kg" />
    </ScalarVariable>
    <ScalarVariable name="J_p" valueReference="10" description="payload (tool) inertia about the tip of link 2 [source: chosen: 0.5 kg cylinder of radius 28 mm]" causality="parameter" variability="fixed">
      <Real start="0.0002" unit="kg.m2" />
    </ScalarVariable>
    <ScalarVariable name="zeta" valueReference="11" description="modal viscous damping ratio of every flexible mode [source: chosen: typical of bolted aluminium strips (0.5-2 %)]" causality="parameter" variability="fixed">
      <Real start="0.01" />
    </ScalarVariable>
    <ScalarVariable name="q_r0_1" valueReference="12" description="initial angle of joint 1 [source: the paper scenario's start: tool on the 0.85 m edge at r_t = -0.08 m, elbow up, by rigid inverse kinematics (fmus/startpose.py)]" causality="parameter" variability="fixed">
      <Real start="-0.8730586630652782" unit="rad" />
    </ScalarVariable>
    <ScalarVariable name="q_r0_2" valueReference="13" description="initial angle of joint 2 (relative to link 1's tip) [source: the paper scenario's start: tool on the 0.85 m edge at r_t = -0.08 m, elbow up, by rigid inverse kinematics (fmus/startpose.py)]" causality="parameter" variability="fixed">
      <Real start="1.5584349008718834" unit="rad" />
    </ScalarVariable>
    <ScalarVariable name="thick1" valueReference="14" description="thickness of link 1 in the bending plane (for strain) [source: chosen geometry (10 mm)]" causality="parameter" variability="fixed">
      <Real start="0.01" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="thick2" valueReference="15" description="thickness of link 2 in the bending plane (for strain) [source: chosen geometry (8 mm)]" causality="parameter" variability="fixed">
      <Real start="0.008" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="J_m1" valueReference="16" description="reflected rotor inertia of drive 1, n^2 J_rotor, on theta_1 [source: 128^2 x (rotor + gear) of Njeri, Sasaki &amp; Matsushita, ROBOMECH J. 5:28 (2018), Table 2: servo T511-012EL8 rotor 3.7e-5 kg m2, mass 0.95 kg; harmonic drive CSF-17-100 7.9e-6 kg m2; 128:1 as the paper's arm]" causality="parameter" variability="fixed">
      <Real start="0.7356416" unit="kg.m2" />
    </ScalarVariable>
    <ScalarVariable name="J_m2" valueReference="17" description="reflected rotor inertia of drive 2, n^2 J_rotor, on theta_2 [source: 100^2 x (rotor + gear) of Njeri, Sasaki &amp; Matsushita, ROBOMECH J. 5:28 (2018), Table 2: servo T511-012EL8 rotor 3.7e-5 kg m2, mass 0.95 kg; harmonic drive CSF-17-100 7.9e-6 kg m2; 100:1 as the paper's arm]" causality="parameter" variability="fixed">
      <Real start="0.449" unit="kg.m2" />
    </ScalarVariable>
    <ScalarVariable name="gravity" valueReference="18" description="1: gravity 9.81 m/s2 along -x2; 0: none [source: paper: gravity neglected (arm in a horizontal plane)]" causality="parameter" variability="fixed">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="h_max" valueReference="19" description="largest internal integrator substep; a communication step h is split into ceil(h / h_max) equal substeps [source: integrator error study in fmus/plant/readme.md]" causality="parameter" variability="fixed">
      <Real start="0.001" unit="s" />
    </ScalarVariable>
    <ScalarVariable name="integrator" valueReference="20" description="internal integrator: 0 classical RK4 (4 evaluations per substep), 1 Dormand-Prince 8th order on the fixed grid (12) [source: fmus/plant/readme.md (integrator)]" causality="parameter" variability="fixed">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="saturation" valueReference="21" description="1: each joint torque clipped to [-tau_max_i, tau_max_i]; 0: ideal drives [source: chosen: off, as the paper's model]" causality="parameter" variability="fixed">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="tau_max1" valueReference="22" description="torque limit of drive 1 at the joint, n x motor torque [source: 128 x rated torque 0.34 N m of the servo T511-012EL8 (Njeri, Sasaki &amp; Matsushita, ROBOMECH J. 5:28 (2018), Table 2)]" causality="parameter" variability="fixed">
      <Real start="43.52" unit="N.m" />
    </ScalarVariable>
    <ScalarVariable name="tau_max2" valueReference="23" description="torque limit of drive 2 at the joint, n x motor torque [source: 100 x rated torque 0.34 N m of the servo T511-012EL8 (Njeri, Sasaki &amp; Matsushita, ROBOMECH J. 5:28 (2018), Table 2)]" causality="parameter" variability="fixed">
      <Real start="34.0" unit="N.m" />
    </ScalarVariable>
    <ScalarVariable name="friction" valueReference="24" description="1: Coulomb and viscous joint friction f_c_i tanh(dq_r_i / dq_reg) + f_v_i dq_r_i opposes each joint; 0: none [source: chosen: off, as the paper's model]" causality="parameter" variability="fixed">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="f_c1" valueReference="25" description="Coulomb friction of joint 1 (joint side, n x motor side) [source: 128 x motor-side friction chosen (the cited drive table gives none): Coulomb 0.01 N m (3 % of the servo's rated 0.34 N m), viscous 1e-5 N m s/rad; readme, Drives]" causality="parameter" variability="fixed">
      <Real start="1.28" unit="N.m" />
    </ScalarVariable>
    <ScalarVariable name="f_c2" valueReference="26" description="Coulomb friction of joint 2 (joint side, n x motor side) [source: 100 x motor-side friction chosen (the cited drive table gives none): Coulomb 0.01 N m (3 % of the servo's rated 0.34 N m), viscous 1e-5 N m s/rad; readme, Drives]" causality="parameter" variability="fixed">
      <Real start="1.0" unit="N.m" />
    </ScalarVariable>
    <ScalarVariable name="f_v1" valueReference="27" description="viscous friction of joint 1 (joint side, n^2 x motor side) [source: 128^2 x motor-side friction chosen (the cited drive table gives none): Coulomb 0.01 N m (3 % of the servo's rated 0.34 N m), viscous 1e-5 N m s/rad; readme, Drives]" causality="parameter" variability="fixed">
      <Real start="0.16384" unit="N.m.s/rad" />
    </ScalarVariable>
    <ScalarVariable name="f_v2" valueReference="28" description="viscous friction of joint 2 (joint side, n^2 x motor side) [source: 100^2 x motor-side friction chosen (the cited drive table gives none): Coulomb 0.01 N m (3 % of the servo's rated 0.34 N m), viscous 1e-5 N m s/rad; readme, Drives]" causality="parameter" variability="fixed">
      <Real start="0.1" unit="N.m.s/rad" />
    </ScalarVariable>
    <ScalarVariable name="dq_reg" valueReference="29" description="regularization rate of the Coulomb friction: sign(dq) -&gt; tanh(dq / dq_reg) [source: chosen: below the paper scenario's joint rates (5-30 mrad/s); readme, Drives]" causality="parameter" variability="fixed">
      <Real start="0.001" unit="rad/s" />
    </ScalarVariable>
    <ScalarVariable name="x_g_1" valueReference="30" description="strain gauge 1 on link 1: distance from joint 1 [source: chosen: the two gauges of a link straddle the curvature node of its second mode (fmus/plant/readme.md, strain gauges: condition numbers)]" causality="parameter" variability="fixed">
      <Real start="0.13" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="x_g_2" valueReference="31" description="strain gauge 2 on link 1: distance from joint 1 [source: chosen: the two gauges of a link straddle the curvature node of its second mode (fmus/plant/readme.md, strain gauges: condition numbers)]" causality="parameter" variability="fixed">
      <Real start="0.46" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="x_g_3" valueReference="32" description="strain gauge 3 on link 2: distance from joint 2 [source: chosen: the two gauges of a link straddle the curvature node of its second mode (fmus/plant/readme.md, strain gauges: condition numbers)]" causality="parameter" variability="fixed">
      <Real start="0.1" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="x_g_4" valueReference="33" description="strain gauge 4 on link 2: distance from joint 2 [source: chosen: the two gauges of a link straddle the curvature node of its second mode (fmus/plant/readme.md, strain gauges: condition numbers)]" causality="parameter" variability="fixed">
      <Real start="0.37" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="force_jacobian" valueReference="34" description="1: F_tip linear in the tool's state over a step, F_tip + dF_dx (x_tip - x_tip0) + dF_dv (v_tip - v_tip0) about the tool state the force was computed from (inputs dF_dx, dF_dv, and its time t_s); 0: F_tip held [source: Kuebler &amp; Schiehlen 2000, applied-force coupling with the interface Jacobian (fmus/plant/readme.md)]" causality="parameter" variability="fixed">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="mode_freq[1]" valueReference="35" description="clamped-mass mode frequencies: link 1 mode 1, link 1 mode 2, link 2 mode 1, link 2 mode 2" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz" />
    </ScalarVariable>
    <ScalarVariable name="mode_freq[2]" valueReference="36" description="clamped-mass mode frequencies: link 1 mode 1, link 1 mode 2, link 2 mode 1, link 2 mode 2" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz" />
    </ScalarVariable>
    <ScalarVariable name="mode_freq[3]" valueReference="37" description="clamped-mass mode frequencies: link 1 mode 1, link 1 mode 2, link 2 mode 1, link 2 mode 2" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz" />
    </ScalarVariable>
    <ScalarVariable name="mode_freq[4]" valueReference="38" description="clamped-mass mode frequencies: link 1 mode 1, link 1 mode 2, link 2 mode 1, link 2 mode 2" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Hz" />
    </ScalarVariable>
    <ScalarVariable name="tau[1]" valueReference="39" description="joint torques" causality="input" variability="continuous">
      <Real start="0.1621249999999998" unit="N.m" />
    </ScalarVariable>
    <ScalarVariable name="tau[2]" valueReference="40" description="joint torques" causality="input" variability="continuous">
      <Real start="-0.7583959275098768" unit="N.m" />
    </ScalarVariable>
    <ScalarVariable name="F_tip[1]" valueReference="41" description="force on the tool tip, world frame" causality="input" variability="continuous">
      <Real start="0.0" unit="N" />
    </ScalarVariable>
    <ScalarVariable name="F_tip[2]" valueReference="42" description="force on the tool tip, world frame" causality="input" variability="continuous">
      <Real start="0.0" unit="N" />
    </ScalarVariable>
    <ScalarVariable name="dF_dx[1]" valueReference="43" description="Jacobian dF_tip/dx_tip, row-major 2x2, world frame (used with force_jacobian = 1)" causality="input" variability="continuous">
      <Real start="0.0" unit="N/m" />
    </ScalarVariable>
    <ScalarVariable name="dF_dx[2]" valueReference="44" description="Jacobian dF_tip/dx_tip, row-major 2x2, world frame (used with force_jacobian = 1)" causality="input" variability="continuous">
      <Real start="0.0" unit="N/m" />
    </ScalarVariable>
    <ScalarVariable name="dF_dx[3]" valueReference="45" description="Jacobian dF_tip/dx_tip, row-major 2x2, world frame (used with force_jacobian = 1)" causality="input" variability="continuous">
      <Real start="0.0" unit="N/m" />
    </ScalarVariable>
    <ScalarVariable name="dF_dx[4]" valueReference="46" description="Jacobian dF_tip/dx_tip, row-major 2x2, world frame (used with force_jacobian = 1)" causality="input" variability="continuous">
      <Real start="0.0" unit="N/m" />
    </ScalarVariable>
    <ScalarVariable name="dF_dv[1]" valueReference="47" description="Jacobian dF_tip/dv_tip, row-major 2x2, world frame (used with force_jacobian = 1)" causality="input" variability="continuous">
      <Real start="0.0" unit="N.s/m" />
    </ScalarVariable>
    <ScalarVariable name="dF_dv[2]" valueReference="48" description="Jacobian dF_tip/dv_tip, row-major 2x2, world frame (used with force_jacobian = 1)" causality="input" variability="continuous">
      <Real start="0.0" unit="N.s/m" />
    </ScalarVariable>
    <ScalarVariable name="dF_dv[3]" valueReference="49" description="Jacobian dF_tip/dv_tip, row-major 2x2, world frame (used with force_jacobian = 1)" causality="input" variability="continuous">
      <Real start="0.0" unit="N.s/m" />
    </ScalarVariable>
    <ScalarVariable name="dF_dv[4]" valueReference="50" description="Jacobian dF_tip/dv_tip, row-major 2x2, world frame (used with force_jacobian = 1)" causality="input" variability="continuous">
      <Real start="0.0" unit="N.s/m" />
    </ScalarVariable>
    <ScalarVariable name="q_r[1]" valueReference="51" description="joint angles theta_1, theta_2 (theta_2 relative to link 1's tip frame)" causality="output" variability="continuous">
      <Real unit="rad" />
    </ScalarVariable>
    <ScalarVariable name="q_r[2]" valueReference="52" description="joint angles theta_1, theta_2 (theta_2 relative to link 1's tip frame)" causality="output" variability="continuous">
      <Real unit="rad" />
    </ScalarVariable>
    <ScalarVariable name="dq_r[1]" valueReference="53" description="joint rates" causality="output" variability="continuous">
      <Real unit="rad/s" />
    </ScalarVariable>
    <ScalarVariable name="dq_r[2]" valueReference="54" description="joint rates" causality="output" variability="continuous">
      <Real unit="rad/s" />
    </ScalarVariable>
    <ScalarVariable name="q_f[1]" valueReference="55" description="modal coordinates (link 1 mode 1, link 1 mode 2, link 2 mode 1, link 2 mode 2), in m.kg^(1/2): the modes have unit generalized mass (FMI units cannot express the half power)" causality="output" variability="continuous">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="q_f[2]" valueReference="56" description="modal coordinates (link 1 mode 1, link 1 mode 2, link 2 mode 1, link 2 mode 2), in m.kg^(1/2): the modes have unit generalized mass (FMI units cannot express the half power)" causality="output" variability="continuous">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="q_f[3]" valueReference="57" description="modal coordinates (link 1 mode 1, link 1 mode 2, link 2 mode 1, link 2 mode 2), in m.kg^(1/2): the modes have unit generalized mass (FMI units cannot express the half power)" causality="output" variability="continuous">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="q_f[4]" valueReference="58" description="modal coordinates (link 1 mode 1, link 1 mode 2, link 2 mode 1, link 2 mode 2), in m.kg^(1/2): the modes have unit generalized mass (FMI units cannot express the half power)" causality="output" variability="continuous">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="dq_f[1]" valueReference="59" description="modal coordinate rates, in m.kg^(1/2)/s" causality="output" variability="continuous">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="dq_f[2]" valueReference="60" description="modal coordinate rates, in m.kg^(1/2)/s" causality="output" variability="continuous">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="dq_f[3]" valueReference="61" description="modal coordinate rates, in m.kg^(1/2)/s" causality="output" variability="continuous">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="dq_f[4]" valueReference="62" description="modal coordinate rates, in m.kg^(1/2)/s" causality="output" variability="continuous">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="x_tip[1]" valueReference="63" description="tool tip position, world frame" causality="output" variability="continuous">
      <Real unit="m" />
    </ScalarVariable>
    <ScalarVariable name="x_tip[2]" valueReference="64" description="tool tip position, world frame" causality="output" variability="continuous">
      <Real unit="m" />
    </ScalarVariable>
    <ScalarVariable name="v_tip[1]" valueReference="65" description="tool tip velocity, world frame" causality="output" variability="continuous">
      <Real unit="m/s" />
    </ScalarVariable>
    <ScalarVariable name="v_tip[2]" valueReference="66" description="tool tip velocity, world frame" causality="output" variability="continuous">
      <Real unit="m/s" />
    </ScalarVariable>
    <ScalarVariable name="strain[1]" valueReference="67" description="bending strain at the root surface of each link (strain gauges)" causality="output" variability="continuous">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="strain[2]" valueReference="68" description="bending strain at the root surface of each link (strain gauges)" causality="output" variability="continuous">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="tip_deflection[1]" valueReference="69" description="tip position minus the rigid-arm tip position at the same joint angles" causality="output" variability="continuous">
      <Real unit="m" />
    </ScalarVariable>
    <ScalarVariable name="tip_deflection[2]" valueReference="70" description="tip position minus the rigid-arm tip position at the same joint angles" causality="output" variability="continuous">
      <Real unit="m" />
    </ScalarVariable>
    <ScalarVariable name="energy" valueReference="71" description="kinetic + elastic (+ gravity) energy" causality="output" variability="continuous">
      <Real unit="N.m" />
    </ScalarVariable>
    <ScalarVariable name="tau_applied[1]" valueReference="72" description="joint torques the drives apply at the state: the input held over the last step, clipped to +-tau_max (saturation = 1), less the joint friction at dq_r (friction = 1)" causality="output" variability="continuous">
      <Real unit="N.m" />
    </ScalarVariable>
    <ScalarVariable name="tau_applied[2]" valueReference="73" description="joint torques the drives apply at the state: the input held over the last step, clipped to +-tau_max (saturation = 1), less the joint friction at dq_r (friction = 1)" causality="output" variability="continuous">
      <Real unit="N.m" />
    </ScalarVariable>
    <ScalarVariable name="eps[1]" valueReference="74" description="surface bending strain at the strain gauges x_g_1 .. x_g_4 (gauges 1, 2 on link 1, 3, 4 on link 2; -thick/2 w''(x_g), +y surface)" causality="output" variability="continuous">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="eps[2]" valueReference="75" description="surface bending strain at the strain gauges x_g_1 .. x_g_4 (gauges 1, 2 on link 1, 3, 4 on link 2; -thick/2 w''(x_g), +y surface)" causality="output" variability="continuous">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="eps[3]" valueReference="76" description="surface bending strain at the strain gauges x_g_1 .. x_g_4 (gauges 1, 2 on link 1, 3, 4 on link 2; -thick/2 w''(x_g), +y surface)" causality="output" variability="continuous">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="eps[4]" valueReference="77" description="surface bending strain at the strain gauges x_g_1 .. x_g_4 (gauges 1, 2 on link 1, 3, 4 on link 2; -thick/2 w''(x_g), +y surface)" causality="output" variability="continuous">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="t_x" valueReference="78" description="time of the state the outputs describe" causality="output" variability="discrete">
      <Real unit="s" />
    </ScalarVariable>
    <ScalarVariable name="t_s" valueReference="79" description="time of the tool state F_tip, dF_dx, dF_dv were computed from (the process's t_s; used with force_jacobian = 1)" causality="input" variability="discrete">
      <Real start="0.0" unit="s" />
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="52" dependencies="" />
      <Unknown index="53" dependencies="" />
      <Unknown index="54" dependencies="" />
      <Unknown index="55" dependencies="" />
      <Unknown index="56" dependencies="" />
      <Unknown index="57" dependencies="" />
      <Unknown index="58" dependencies="" />
      <Unknown index="59" dependencies="" />
      <Unknown index="60" dependencies="" />
      <Unknown index="61" dependencies="" />
      <Unknown index="62" dependencies="" />
      <Unknown index="63" dependencies="" />
      <Unknown index="64" dependencies="" />
      <Unknown index="65" dependencies="" />
      <Unknown index="66" dependencies="" />
      <Unknown index="67" dependencies="" />
      <Unknown index="68" dependencies="" />
      <Unknown index="69" dependencies="" />
      <Unknown index="70" dependencies="" />
      <Unknown index="71" dependencies="" />
      <Unknown index="72" dependencies="" />
      <Unknown index="73" dependencies="" />
      <Unknown index="74" dependencies="" />
      <Unknown index="75" dependencies="" />
      <Unknown index="76" dependencies="" />
      <Unknown index="77" dependencies="" />
      <Unknown index="78" dependencies="" />
      <Unknown index="79" dependencies="" />
    </Outputs>
    <InitialUnknowns>
      <Unknown index="36" />
      <Unknown index="37" />
      <Unknown index="38" />
      <Unknown index="39" />
      <Unknown index="52" />
      <Unknown index="53" />
      <Unknown index="54" />
      <Unknown index="55" />
      <Unknown index="56" />
      <Unknown index="57" />
      <Unknown index="58" />
      <Unknown index="59" />
      <Unknown index="60" />
      <Unknown index="61" />
      <Unknown index="62" />
      <Unknown index="63" />
      <Unknown index="64" />
      <Unknown index="65" />
      <Unknown index="66" />
      <Unknown index="67" />
      <Unknown index="68" />
      <Unknown index="69" />
      <Unknown index="70" />
      <Unknown index="71" />
      <Unknown index="72" />
      <Unknown index="73" />
      <Unknown index="74" />
      <Unknown index="75" />
      <Unknown index="76" />
      <Unknown index="77" />
      <Unknown index="78" />
      <Unknown index="79" />
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>