<?xml version='1.0' encoding='UTF-8'?>
<fmiModelDescription fmiVersion="2.0" modelName="ControllerNative" guid="{509b8ae5-9326-4a9d-8541-620731b3187e}" generationTool="hand-written C (deburr fmus/controller/native)" variableNamingConvention="structured" author="deburr developers" license="MIT" version="0.1.0" description="Composite adaptive hybrid force/position controller of the flexible arm, slow + fast subsystem, C implementation (Lin &amp; Fu eq. 25-42).">
  <CoSimulation modelIdentifier="ControllerNative" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false">
    <SourceFiles>
      <File name="model.c" />
      <File name="contour.c" />
      <File name="design.c" />
      <File name="arm.c" />
      <File name="law.c" />
      <File name="linalg.c" />
      <File name="eigen.c" />
      <File name="twolink.c" />
      <File name="fmi2.c" />
      <File name="params.c" />
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="1/(kg.m2.s3)">
      <BaseUnit kg="-1" m="-2" s="-3" />
    </Unit>
    <Unit name="1/(m2.s4)">
      <BaseUnit m="-2" s="-4" />
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1" />
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2" />
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2" />
    </Unit>
    <Unit name="N.m/s">
      <BaseUnit kg="1" m="2" s="-3" />
    </Unit>
    <Unit name="N.m2">
      <BaseUnit kg="1" m="3" s="-2" />
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1" />
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1" />
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2" />
    </Unit>
    <Unit name="kg.m2.s2">
      <BaseUnit kg="1" m="2" s="2" />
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
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2" />
    </Unit>
    <Unit name="m2.s3">
      <BaseUnit m="2" s="3" />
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
    <ScalarVariable name="T" valueReference="0" description="sample period of the control law [source: paper section 4: 300 Hz]" causality="parameter" variability="fixed">
      <Real start="0.0033333333333333335" unit="s" />
    </ScalarVariable>
    <ScalarVariable name="K_r" valueReference="1" description="K_r of eq. 26: s = de_t + K_r e_t [source: chosen (readme: default gains)]" causality="parameter" variability="fixed">
      <Real start="5.0" unit="1/s" />
    </ScalarVariable>
    <ScalarVariable name="K_p" valueReference="2" description="K_p of eq. 28: tangential feedback -K_p s [source: chosen (readme: default gains)]" causality="parameter" variability="fixed">
      <Real start="30.0" unit="N.s/m" />
    </ScalarVariable>
    <ScalarVariable name="Gamma1_inv" valueReference="3" description="Gamma_1^-1 of eq. 36 (scalar times identity); 0 freezes theta_hat1 [source: chosen (readme: default gains)]" causality="parameter" variability="fixed">
      <Real start="10.0" unit="m2.s3" />
    </ScalarVariable>
    <ScalarVariable name="Gamma2_inv" valueReference="4" description="Gamma_2^-1 of eq. 29 (scalar times identity); 0 freezes theta_hat2 [source: chosen (readme: default gains)]" causality="parameter" variability="fixed">
      <Real start="300.0" unit="kg.m2.s2" />
    </ScalarVariable>
    <ScalarVariable name="sigma1" valueReference="5" description="sigma of Remark 2 in the force adaptation eq. 36 [source: chosen (readme: default gains)]" causality="parameter" variability="fixed">
      <Real start="0.0005" unit="1/(m2.s4)" />
    </ScalarVariable>
    <ScalarVariable name="sigma2" valueReference="6" description="sigma of Remark 2 in the motion adaptation eq. 29 [source: chosen (readme: default gains)]" causality="parameter" variability="fixed">
      <Real start="2e-05" unit="1/(kg.m2.s3)" />
    </ScalarVariable>
    <ScalarVariable name="lambda_d" valueReference="7" description="desired contact normal force lambda_d of eq. 33 [source: paper section 4 (simulation: 2.0 N)]" causality="parameter" variability="fixed">
      <Real start="2.0" unit="N" />
    </ScalarVariable>
    <ScalarVariable name="K_dn" valueReference="8" description="added normal damping f_mn -= K_dn dr_n (deviation for the compliant contact; 0 = the paper's eq. 33) [source: readme: deviations]" causality="parameter" variability="fixed">
      <Real start="0.0" unit="N.s/m" />
    </ScalarVariable>
    <ScalarVariable name="v_reg" valueReference="9" description="regularization speed of the cutting-force direction sgn(dr_td) -&gt; clip(dr_td / v_reg, -1, 1) [source: as the process model (process v_reg)]" causality="parameter" variability="fixed">
      <Real start="0.001" unit="m/s" />
    </ScalarVariable>
    <ScalarVariable name="fast_enabled" valueReference="10" description="1: fast-subsystem law eq. 39 on; 0: tau_f = 0 [source: ablation switch of the paper scenario (readme: deviations); 0 leaves the slow law alone]" causality="parameter" variability="fixed">
      <Real start="1.0" />
    </ScalarVariable>
    <ScalarVariable name="adaptive_enabled" valueReference="11" description="1: adaptation eq. 29/36 on; 0: Gamma^-1 = 0 (theta_hat frozen at the nominal value) [source: ablation switch of the paper scenario (readme: deviations); 0 is the law with the nominal parameters]" causality="parameter" variability="fixed">
      <Real start="1.0" />
    </ScalarVariable>
    <ScalarVariable name="deflected_kinematics" valueReference="12" description="1: r, dr and J_rq_r of the slow law from the measured deflections (eq. 8 with J_rq_f); 0: rigid kinematics q_f = 0 (the eps -&gt; 0 slow variables) [source: readme: slow variables]" causality="parameter" variability="fixed">
      <Real start="1.0" />
    </ScalarVariable>
    <ScalarVariable name="compute_delay" valueReference="13" description="1: the torque computed from the samples at kT is applied from (k+1)T (a controller computing between samples); 0: from kT [source: 0: the paper's law (readme: deviations, one-sample delay)]" causality="parameter" variability="fixed">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="fast_E_max" valueReference="14" description="LQR (eq. 39): vibration energy weighted as 1 (Bryson scale of eta) [source: chosen (readme: default gains)]" causality="parameter" variability="fixed">
      <Real start="0.0001" unit="N.m" />
    </ScalarVariable>
    <ScalarVariable name="fast_tau_max" valueReference="15" description="LQR (eq. 39): fast torque tau_f weighted as 1 [source: chosen (readme: default gains)]" causality="parameter" variability="fixed">
      <Real start="0.5" unit="N.m" />
    </ScalarVariable>
    <ScalarVariable name="fast_dtau_max" valueReference="16" description="LQR (eq. 39): torque rate d tau_f/dt weighted as 1 [source: chosen (readme: default gains)]" causality="parameter" variability="fixed">
      <Real start="50.0" unit="N.m/s" />
    </ScalarVariable>
    <ScalarVariable name="fast_beta" valueReference="17" description="LQR prescribed degree of stability: all poles of eq. 40 left of -fast_beta [source: chosen (readme: default gains)]" causality="parameter" variability="fixed">
      <Real start="1.0" unit="1/s" />
    </ScalarVariable>
    <ScalarVariable name="ws_r_t_lo" valueReference="18" description="workspace of the fast design (edge points r_n = 0): lowest r_t [source: scenarios: r_t in [-0.1, 0.1] m]" causality="parameter" variability="fixed">
      <Real start="-0.1" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="ws_r_t_hi" valueReference="19" description="workspace of the fast design (edge points r_n = 0): highest r_t [source: scenarios: r_t in [-0.1, 0.1] m]" causality="parameter" variability="fixed">
      <Real start="0.1" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="elbow" valueReference="20" description="inverse-kinematics branch for the design points: 1 = q2 &gt; 0, -1 = q2 &lt; 0 [source: chosen]" causality="parameter" variability="fixed">
      <Real start="1.0" />
    </ScalarVariable>
    <ScalarVariable name="edge_kind" valueReference="21" description="edge shape: 0 straight edge x1 = L, 1 circular arc, 2 contour (the table edge) [source: as the process FMU]" causality="parameter" variability="fixed">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="L" valueReference="22" description="straight edge position x1 = L [source: paper section 4: L = 0.85 m]" causality="parameter" variability="fixed">
      <Real start="0.85" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="c1" valueReference="23" description="arc centre, world x1 [source: as the process FMU]" causality="parameter" variability="fixed">
      <Real start="1.05" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="c2" valueReference="24" description="arc centre, world x2 [source: as the process FMU]" causality="parameter" variability="fixed">
      <Real start="0.0" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="R" valueReference="25" description="arc radius [source: as the process FMU]" causality="parameter" variability="fixed">
      <Real start="0.2" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="nom_l1" valueReference="26" description="nominal model: length of link 1 [source: the plant's default arm LAB_ARM (sources in fmus/plant/readme.md)]" causality="parameter" variability="fixed">
      <Real start="0.6" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="nom_l2" valueReference="27" description="nominal model: length of link 2 [source: the plant's default arm LAB_ARM (sources in fmus/plant/readme.md)]" causality="parameter" variability="fixed">
      <Real start="0.6" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="nom_rho1" valueReference="28" description="nominal model: linear mass density of link 1 [source: the plant's default arm LAB_ARM (sources in fmus/plant/readme.md)]" causality="parameter" variability="fixed">
      <Real start="1.35" unit="kg/m" />
    </ScalarVariable>
    <ScalarVariable name="nom_rho2" valueReference="29" description="nominal model: linear mass density of link 2 [source: the plant's default arm LAB_ARM (sources in fmus/plant/readme.md)]" causality="parameter" variability="fixed">
      <Real start="0.864" unit="kg/m" />
    </ScalarVariable>
    <ScalarVariable name="nom_EI1" valueReference="30" description="nominal model: flexural rigidity of link 1 [source: the plant's default arm LAB_ARM (sources in fmus/plant/readme.md)]" causality="parameter" variability="fixed">
      <Real start="287.08333333333337" unit="N.m2" />
    </ScalarVariable>
    <ScalarVariable name="nom_EI2" valueReference="31" description="nominal model: flexural rigidity of link 2 [source: the plant's default arm LAB_ARM (sources in fmus/plant/readme.md)]" causality="parameter" variability="fixed">
      <Real start="117.58933333333334" unit="N.m2" />
    </ScalarVariable>
    <ScalarVariable name="nom_m_h2" valueReference="32" description="nominal model: mass of hub 2 (elbow drive), at the tip of link 1 [source: the plant's default arm LAB_ARM (sources in fmus/plant/readme.md)]" causality="parameter" variability="fixed">
      <Real start="1.3" unit="kg" />
    </ScalarVariable>
    <ScalarVariable name="nom_J_h1" valueReference="33" description="nominal model: inertia of hub 1, rotating with link 1's root frame [source: the plant's default arm LAB_ARM (sources in fmus/plant/readme.md)]" causality="parameter" variability="fixed">
      <Real start="0.00025" unit="kg.m2" />
    </ScalarVariable>
    <ScalarVariable name="nom_J_h2" valueReference="34" description="nominal model: inertia of hub 2, rotating with link 2's root frame [source: the plant's default arm LAB_ARM (sources in fmus/plant/readme.md)]" causality="parameter" variability="fixed">
      <Real start="0.001" unit="kg.m2" />
    </ScalarVariable>
    <ScalarVariable name="nom_m_p" valueReference="35" description="nominal model: payload (tool) mass at the tip of link 2 [source: the plant's default arm LAB_ARM (sources in fmus/plant/readme.md)]" causality="parameter" variability="fixed">
      <Real start="0.5" unit="kg" />
    </ScalarVariable>
    <ScalarVariable name="nom_J_p" valueReference="36" description="nominal model: payload (tool) inertia about the tip of link 2 [source: the plant's default arm LAB_ARM (sources in fmus/plant/readme.md)]" causality="parameter" variability="fixed">
      <Real start="0.0002" unit="kg.m2" />
    </ScalarVariable>
    <ScalarVariable name="nom_zeta" valueReference="37" description="nominal model: modal viscous damping ratio of every flexible mode [source: the plant's default arm LAB_ARM (sources in fmus/plant/readme.md)]" causality="parameter" variability="fixed">
      <Real start="0.01" />
    </ScalarVariable>
    <ScalarVariable name="nom_J_m1" valueReference="38" description="nominal model: reflected rotor inertia of drive 1, n^2 J_rotor, on theta_1 [source: the plant's default arm LAB_ARM (sources in fmus/plant/readme.md)]" causality="parameter" variability="fixed">
      <Real start="0.7356416" unit="kg.m2" />
    </ScalarVariable>
    <ScalarVariable name="nom_J_m2" valueReference="39" description="nominal model: reflected rotor inertia of drive 2, n^2 J_rotor, on theta_2 [source: the plant's default arm LAB_ARM (sources in fmus/plant/readme.md)]" causality="parameter" variability="fixed">
      <Real start="0.449" unit="kg.m2" />
    </ScalarVariable>
    <ScalarVariable name="nom_gravity" valueReference="40" description="nominal model: 1: gravity 9.81 m/s2 along -x2; 0: none [source: the plant's default arm LAB_ARM (sources in fmus/plant/readme.md)]" causality="parameter" variability="fixed">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="lyapunov_margin" valueReference="41" description="Theorem 3.3: lambda_min(Q) / (2 ||P||) of the nominal fast design (eq. 41)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="model_variation" valueReference="42" description="Theorem 3.3: largest ||script B|| (variation of eq. 38's matrices) over the design workspace" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="margin_ratio" valueReference="43" description="lyapunov_margin / model_variation (&gt; 1: the condition of Theorem 3.3 holds)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="max_real_eig" valueReference="44" description="largest real part of the eigenvalues of eq. 40 over the workspace (&lt; 0: Hurwitz)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="max_spectral_radius" valueReference="45" description="largest spectral radius of the sampled fast loop over the workspace (&lt; 1: stable)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="q_r[1]" valueReference="46" description="joint angles theta_1, theta_2 (encoders)" causality="input" variability="discrete">
      <Real start="-0.8730586630652782" unit="rad" />
    </ScalarVariable>
    <ScalarVariable name="q_r[2]" valueReference="47" description="joint angles theta_1, theta_2 (encoders)" causality="input" variability="discrete">
      <Real start="1.5584349008718834" unit="rad" />
    </ScalarVariable>
    <ScalarVariable name="dq_r[1]" valueReference="48" description="joint rates (encoders)" causality="input" variability="discrete">
      <Real start="0.0" unit="rad/s" />
    </ScalarVariable>
    <ScalarVariable name="dq_r[2]" valueReference="49" description="joint rates (encoders)" causality="input" variability="discrete">
      <Real start="0.0" unit="rad/s" />
    </ScalarVariable>
    <ScalarVariable name="q_f[1]" valueReference="50" description="modal coordinates (strain gauges; m.kg^1/2, unit-generalized-mass modes): link1 mode1, link1 mode2, link2 mode1, link2 mode2" causality="input" variability="discrete">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="q_f[2]" valueReference="51" description="modal coordinates (strain gauges; m.kg^1/2, unit-generalized-mass modes): link1 mode1, link1 mode2, link2 mode1, link2 mode2" causality="input" variability="discrete">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="q_f[3]" valueReference="52" description="modal coordinates (strain gauges; m.kg^1/2, unit-generalized-mass modes): link1 mode1, link1 mode2, link2 mode1, link2 mode2" causality="input" variability="discrete">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="q_f[4]" valueReference="53" description="modal coordinates (strain gauges; m.kg^1/2, unit-generalized-mass modes): link1 mode1, link1 mode2, link2 mode1, link2 mode2" causality="input" variability="discrete">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="dq_f[1]" valueReference="54" description="modal coordinate rates (m.kg^1/2/s)" causality="input" variability="discrete">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="dq_f[2]" valueReference="55" description="modal coordinate rates (m.kg^1/2/s)" causality="input" variability="discrete">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="dq_f[3]" valueReference="56" description="modal coordinate rates (m.kg^1/2/s)" causality="input" variability="discrete">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="dq_f[4]" valueReference="57" description="modal coordinate rates (m.kg^1/2/s)" causality="input" variability="discrete">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="lambda" valueReference="58" description="contact normal force magnitude (force sensor, &gt;= 0)" causality="input" variability="discrete">
      <Real start="0.0" unit="N" />
    </ScalarVariable>
    <ScalarVariable name="f_t" valueReference="59" description="tangential cutting force magnitude (force sensor, &gt;= 0)" causality="input" variability="discrete">
      <Real start="0.0" unit="N" />
    </ScalarVariable>
    <ScalarVariable name="r_td" valueReference="60" description="desired tangential position" causality="input" variability="discrete">
      <Real start="-0.07998333333333335" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="dr_td" valueReference="61" description="desired tangential velocity" causality="input" variability="discrete">
      <Real start="0.0" unit="m/s" />
    </ScalarVariable>
    <ScalarVariable name="ddr_td" valueReference="62" description="desired tangential acceleration" causality="input" variability="discrete">
      <Real start="0.0" unit="m/s2" />
    </ScalarVariable>
    <ScalarVariable name="tau[1]" valueReference="63" description="joint torques tau = tau_bar + tau_f (eq. 42)" causality="output" variability="discrete">
      <Real unit="N.m" />
    </ScalarVariable>
    <ScalarVariable name="tau[2]" valueReference="64" description="joint torques tau = tau_bar + tau_f (eq. 42)" causality="output" variability="discrete">
      <Real unit="N.m" />
    </ScalarVariable>
    <ScalarVariable name="tau_bar[1]" valueReference="65" description="slow torque J_rq_r' [f_mn; f_mt] (eq. 17)" causality="output" variability="discrete">
      <Real unit="N.m" />
    </ScalarVariable>
    <ScalarVariable name="tau_bar[2]" valueReference="66" description="slow torque J_rq_r' [f_mn; f_mt] (eq. 17)" causality="output" variability="discrete">
      <Real unit="N.m" />
    </ScalarVariable>
    <ScalarVariable name="tau_f[1]" valueReference="67" description="fast torque, state of eq. 39" causality="output" variability="discrete">
      <Real unit="N.m" />
    </ScalarVariable>
    <ScalarVariable name="tau_f[2]" valueReference="68" description="fast torque, state of eq. 39" causality="output" variability="discrete">
      <Real unit="N.m" />
    </ScalarVariable>
    <ScalarVariable name="theta_hat1[1]" valueReference="69" description="force-law estimate (eq. 36), p1..p6" causality="output" variability="discrete">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="theta_hat1[2]" valueReference="70" description="force-law estimate (eq. 36), p1..p6" causality="output" variability="discrete">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="theta_hat1[3]" valueReference="71" description="force-law estimate (eq. 36), p1..p6" causality="output" variability="discrete">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="theta_hat1[4]" valueReference="72" description="force-law estimate (eq. 36), p1..p6" causality="output" variability="discrete">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="theta_hat1[5]" valueReference="73" description="force-law estimate (eq. 36), p1..p6" causality="output" variability="discrete">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="theta_hat1[6]" valueReference="74" description="force-law estimate (eq. 36), p1..p6" causality="output" variability="discrete">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="theta_hat2[1]" valueReference="75" description="motion-law estimate (eq. 29), p1..p6" causality="output" variability="discrete">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="theta_hat2[2]" valueReference="76" description="motion-law estimate (eq. 29), p1..p6" causality="output" variability="discrete">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="theta_hat2[3]" valueReference="77" description="motion-law estimate (eq. 29), p1..p6" causality="output" variability="discrete">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="theta_hat2[4]" valueReference="78" description="motion-law estimate (eq. 29), p1..p6" causality="output" variability="discrete">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="theta_hat2[5]" valueReference="79" description="motion-law estimate (eq. 29), p1..p6" causality="output" variability="discrete">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="theta_hat2[6]" valueReference="80" description="motion-law estimate (eq. 29), p1..p6" causality="output" variability="discrete">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="s" valueReference="81" description="sliding variable s = de_t + K_r e_t (eq. 26)" causality="output" variability="discrete">
      <Real unit="m/s" />
    </ScalarVariable>
    <ScalarVariable name="e_t" valueReference="82" description="tangential tracking error r_t - r_td (eq. 25)" causality="output" variability="discrete">
      <Real unit="m" />
    </ScalarVariable>
    <ScalarVariable name="e_f" valueReference="83" description="force error lambda_d - lambda (eq. 34)" causality="output" variability="discrete">
      <Real unit="N" />
    </ScalarVariable>
    <ScalarVariable name="f_mn" valueReference="84" description="normal generalized force of the slow law (eq. 33')" causality="output" variability="discrete">
      <Real unit="N" />
    </ScalarVariable>
    <ScalarVariable name="f_mt" valueReference="85" description="tangential generalized force of the slow law (eq. 28)" causality="output" variability="discrete">
      <Real unit="N" />
    </ScalarVariable>
    <ScalarVariable name="r_n" valueReference="86" description="controller's r_n of the tool (eq. 8, with deflections)" causality="output" variability="discrete">
      <Real unit="m" />
    </ScalarVariable>
    <ScalarVariable name="r_t" valueReference="87" description="controller's r_t of the tool (eq. 8, with deflections)" causality="output" variability="discrete">
      <Real unit="m" />
    </ScalarVariable>
    <ScalarVariable name="dr_n" valueReference="88" description="controller's dr_n (eq. 8)" causality="output" variability="discrete">
      <Real unit="m/s" />
    </ScalarVariable>
    <ScalarVariable name="dr_t" valueReference="89" description="controller's dr_t (eq. 8)" causality="output" variability="discrete">
      <Real unit="m/s" />
    </ScalarVariable>
    <ScalarVariable name="eta_norm" valueReference="90" description="|xi_eta|: vibration energy about z_bar over fast_E_max, sqrt" causality="output" variability="discrete">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="x_tip[1]" valueReference="91" description="measured tool tip position, world frame (the plant's x_tip; not used by this law)" causality="input" variability="discrete">
      <Real start="0.8499999999999999" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="x_tip[2]" valueReference="92" description="measured tool tip position, world frame (the plant's x_tip; not used by this law)" causality="input" variability="discrete">
      <Real start="-0.08000000000000002" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="v_tip[1]" valueReference="93" description="measured tool tip velocity, world frame (the plant's v_tip; not used by this law)" causality="input" variability="discrete">
      <Real start="0.0" unit="m/s" />
    </ScalarVariable>
    <ScalarVariable name="v_tip[2]" valueReference="94" description="measured tool tip velocity, world frame (the plant's v_tip; not used by this law)" causality="input" variability="discrete">
      <Real start="0.0" unit="m/s" />
    </ScalarVariable>
    <ScalarVariable name="edge" valueReference="95" description="the contour of edge_kind = 2 as its table, the process's parameter edge (fmus/process/contour.py)" causality="parameter" variability="fixed">
      <String start="" />
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="64" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="65" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="66" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="67" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="68" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="69" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="70" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="71" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="72" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="73" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="74" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="75" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="76" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="77" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="78" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="79" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="80" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="81" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="82" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="83" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="84" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="85" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="86" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="87" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="88" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="89" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="90" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
      <Unknown index="91" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 92 93 94 95" />
    </Outputs>
    <InitialUnknowns>
      <Unknown index="42" />
      <Unknown index="43" />
      <Unknown index="44" />
      <Unknown index="45" />
      <Unknown index="46" />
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
      <Unknown index="80" />
      <Unknown index="81" />
      <Unknown index="82" />
      <Unknown index="83" />
      <Unknown index="84" />
      <Unknown index="85" />
      <Unknown index="86" />
      <Unknown index="87" />
      <Unknown index="88" />
      <Unknown index="89" />
      <Unknown index="90" />
      <Unknown index="91" />
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>