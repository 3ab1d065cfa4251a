<?xml version='1.0' encoding='UTF-8'?>
<fmiModelDescription fmiVersion="2.0" modelName="ProcessNative" guid="{9e1b4401-7545-4647-9984-d58d60e78b1d}" generationTool="hand-written C (deburr fmus/process/native)" variableNamingConvention="structured" author="deburr developers" license="MIT" version="0.1.0" description="Deburring process, C implementation: edge in curved coordinates, compliant contact, burr-dependent cutting force (Lin &amp; Fu eq. 1-3).">
  <CoSimulation modelIdentifier="ProcessNative" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false">
    <SourceFiles>
      <File name="model.c" />
      <File name="contour.c" />
      <File name="fmi2.c" />
      <File name="params.c" />
    </SourceFiles>
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2" />
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1" />
    </Unit>
    <Unit name="N.s/m3">
      <BaseUnit kg="1" m="-2" s="-1" />
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2" />
    </Unit>
    <Unit name="m">
      <BaseUnit m="1" />
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1" />
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3" />
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1" />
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
    <ScalarVariable name="edge_kind" valueReference="0" description="edge shape: 0 straight edge x1 = L, 1 circular arc, 2 contour (the table edge) [source: paper section 4 (straight edge); arc and contour added here]" causality="parameter" variability="fixed">
      <Real start="0.0" />
    </ScalarVariable>
    <ScalarVariable name="L" valueReference="1" description="straight edge position x1 = L [source: paper section 4: L = 0.85 m]" causality="parameter" variability="fixed">
      <Real start="0.85" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="c1" valueReference="2" description="arc centre, world x1 [source: chosen: the arc touches the straight edge x1 = 0.85 m at x2 = 0]" causality="parameter" variability="fixed">
      <Real start="1.05" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="c2" valueReference="3" description="arc centre, world x2 [source: chosen (see c1)]" causality="parameter" variability="fixed">
      <Real start="0.0" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="R" valueReference="4" description="arc radius (workpiece = the disc) [source: chosen: curvature visible over the ~0.2 m deburring path]" causality="parameter" variability="fixed">
      <Real start="0.2" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="k_e" valueReference="5" description="contact stiffness: normal force per chamfer depth [source: reasoned: lambda_d = 2 N (paper section 4) gives a 0.1 mm chamfer]" causality="parameter" variability="fixed">
      <Real start="20000.0" unit="N/m" />
    </ScalarVariable>
    <ScalarVariable name="c_e" valueReference="6" description="contact damping [source: reasoned: damping ratio 0.71 for a 1 kg tip mass (c_e = 2 * 0.707 * sqrt(k_e * 1 kg))]" causality="parameter" variability="fixed">
      <Real start="200.0" unit="N.s/m" />
    </ScalarVariable>
    <ScalarVariable name="k_b" valueReference="7" description="b1 per unit burr cross-section: b1 = k_b A_b [source: chosen: b1 = 20..80 N.s/m, feeds 5..20 mm/s at f_td = 0.5 N (paper section 4 force scale)]" causality="parameter" variability="fixed">
      <Real start="800000000.0" unit="N.s/m3" />
    </ScalarVariable>
    <ScalarVariable name="burr_thickness" valueReference="8" description="burr thickness (A_b = h * thickness) [source: chosen: below the 0.1 mm chamfer depth (paper section 2, after [2])]" causality="parameter" variability="fixed">
      <Real start="5e-05" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="b2" valueReference="9" description="process parameter b2 of eq. 2 (normal velocity) [source: paper eq. 3 after [25]: b2 negligibly small]" causality="parameter" variability="fixed">
      <Real start="0.0" unit="N.s/m" />
    </ScalarVariable>
    <ScalarVariable name="b3" valueReference="10" description="threshold force b3 of eq. 2 (P_th / (w R)) [source: chosen: 20 % of f_td = 0.5 N (paper section 4)]" causality="parameter" variability="fixed">
      <Real start="0.1" unit="N" />
    </ScalarVariable>
    <ScalarVariable name="v_reg" valueReference="11" description="speed below which the direction of the cutting force is regularized (sgn(v) -&gt; v / v_reg) [source: chosen: 1/5 of the slowest feed; slope b3/v_reg = 100 N.s/m]" causality="parameter" variability="fixed">
      <Real start="0.001" unit="m/s" />
    </ScalarVariable>
    <ScalarVariable name="n_sections" valueReference="12" description="number of burr sections used (1..4) [source: chosen]" causality="parameter" variability="fixed">
      <Real start="4.0" />
    </ScalarVariable>
    <ScalarVariable name="burr_start" valueReference="13" description="r_t where burr section 1 begins [source: chosen: before the tool start r_t = -0.08 m]" causality="parameter" variability="fixed">
      <Real start="-0.1" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="section_end_1" valueReference="14" description="r_t where burr section 1 ends [source: chosen]" causality="parameter" variability="fixed">
      <Real start="-0.04" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="section_end_2" valueReference="15" description="r_t where burr section 2 ends [source: chosen]" causality="parameter" variability="fixed">
      <Real start="0.0" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="section_end_3" valueReference="16" description="r_t where burr section 3 ends [source: chosen]" causality="parameter" variability="fixed">
      <Real start="0.03" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="section_end_4" valueReference="17" description="r_t where burr section 4 ends [source: chosen]" causality="parameter" variability="fixed">
      <Real start="0.1" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="burr_height_1" valueReference="18" description="burr height in section 1 [source: chosen: b1 = 20 N.s/m, feed 20 mm/s]" causality="parameter" variability="fixed">
      <Real start="0.0005" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="burr_height_2" valueReference="19" description="burr height in section 2 [source: chosen: b1 = 40 N.s/m, feed 10 mm/s]" causality="parameter" variability="fixed">
      <Real start="0.001" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="burr_height_3" valueReference="20" description="burr height in section 3 [source: chosen: b1 = 80 N.s/m, feed 5 mm/s]" causality="parameter" variability="fixed">
      <Real start="0.002" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="burr_height_4" valueReference="21" description="burr height in section 4 [source: chosen: b1 = 32 N.s/m, feed 12.5 mm/s]" causality="parameter" variability="fixed">
      <Real start="0.0008" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="burr_table" valueReference="22" description="CSV file of (r_t [m], burr height [m]) rows replacing the burr sections (absolute, or relative to the host's working folder); empty = use the sections" causality="parameter" variability="fixed">
      <String start="" />
    </ScalarVariable>
    <ScalarVariable name="edge" valueReference="23" description="the contour of edge_kind = 2 as its table: 'left' or 'right' (the side of the material along the direction of travel), then '; line x0 y0 x1 y1' and '; arc cx cy R a0 phi' rows in metres and radians, in the order of travel" causality="parameter" variability="fixed">
      <String start="" />
    </ScalarVariable>
    <ScalarVariable name="burr_profile" valueReference="24" description="burr profile as a table in the value: 'r_t h; r_t h; ...' rows in metres (r_t increasing, h &gt;= 0, linear between rows, 0 outside) replacing the burr sections; empty = use the sections" causality="parameter" variability="fixed">
      <String start="" />
    </ScalarVariable>
    <ScalarVariable name="x_tip[1]" valueReference="25" description="tool tip position in the world frame" causality="input" variability="continuous">
      <Real start="0.8499999999999999" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="x_tip[2]" valueReference="26" description="tool tip position in the world frame" causality="input" variability="continuous">
      <Real start="-0.08000000000000002" unit="m" />
    </ScalarVariable>
    <ScalarVariable name="v_tip[1]" valueReference="27" description="tool tip velocity in the world frame" causality="input" variability="continuous">
      <Real start="0.0" unit="m/s" />
    </ScalarVariable>
    <ScalarVariable name="v_tip[2]" valueReference="28" description="tool tip velocity in the world frame" causality="input" variability="continuous">
      <Real start="0.0" unit="m/s" />
    </ScalarVariable>
    <ScalarVariable name="F_tip[1]" valueReference="29" description="force of the process on the tool, world frame (normal and cutting parts)" causality="output" variability="continuous">
      <Real unit="N" />
    </ScalarVariable>
    <ScalarVariable name="F_tip[2]" valueReference="30" description="force of the process on the tool, world frame (normal and cutting parts)" causality="output" variability="continuous">
      <Real unit="N" />
    </ScalarVariable>
    <ScalarVariable name="lambda" valueReference="31" description="contact normal force (&gt;= 0; pushes the tool out of the workpiece)" causality="output" variability="continuous">
      <Real unit="N" />
    </ScalarVariable>
    <ScalarVariable name="f_t" valueReference="32" description="tangential cutting force magnitude, eq. 2 (0 out of contact)" causality="output" variability="continuous">
      <Real unit="N" />
    </ScalarVariable>
    <ScalarVariable name="r_n" valueReference="33" description="normal curved coordinate Phi(x), &gt; 0 inside the workpiece (eq. 8)" causality="output" variability="continuous">
      <Real unit="m" />
    </ScalarVariable>
    <ScalarVariable name="r_t" valueReference="34" description="tangential curved coordinate Psi(x), arc length along the edge (eq. 8)" causality="output" variability="continuous">
      <Real unit="m" />
    </ScalarVariable>
    <ScalarVariable name="dr_n" valueReference="35" description="normal velocity d r_n/dt = grad Phi . v (eq. 8)" causality="output" variability="continuous">
      <Real unit="m/s" />
    </ScalarVariable>
    <ScalarVariable name="dr_t" valueReference="36" description="tangential velocity d r_t/dt = grad Psi . v (eq. 8)" causality="output" variability="continuous">
      <Real unit="m/s" />
    </ScalarVariable>
    <ScalarVariable name="burr_height" valueReference="37" description="burr height h(r_t) at the tool's foot point on the edge" causality="output" variability="continuous">
      <Real unit="m" />
    </ScalarVariable>
    <ScalarVariable name="chamfer_depth" valueReference="38" description="chamfer depth d = r_n in contact, else 0" causality="output" variability="continuous">
      <Real unit="m" />
    </ScalarVariable>
    <ScalarVariable name="MRR" valueReference="39" description="material removal rate, eq. 1" causality="output" variability="continuous">
      <Real unit="m3/s" />
    </ScalarVariable>
    <ScalarVariable name="removed_volume" valueReference="40" description="removed volume, integral of MRR" causality="output" variability="continuous">
      <Real unit="m3" />
    </ScalarVariable>
    <ScalarVariable name="b1" valueReference="41" description="burr-size process parameter b1 = k_b A_b(r_t) of eq. 2" causality="output" variability="continuous">
      <Real unit="N.s/m" />
    </ScalarVariable>
    <ScalarVariable name="in_contact" valueReference="42" description="1 while the tool penetrates the workpiece (r_n &gt; 0), else 0" causality="output" variability="continuous">
      <Real />
    </ScalarVariable>
    <ScalarVariable name="dF_dx[1]" valueReference="43" description="Jacobian dF_tip/dx_tip, row-major 2x2, world frame: the force's change per tool displacement (for a plant's force_jacobian)" causality="output" variability="continuous">
      <Real unit="N/m" />
    </ScalarVariable>
    <ScalarVariable name="dF_dx[2]" valueReference="44" description="Jacobian dF_tip/dx_tip, row-major 2x2, world frame: the force's change per tool displacement (for a plant's force_jacobian)" causality="output" variability="continuous">
      <Real unit="N/m" />
    </ScalarVariable>
    <ScalarVariable name="dF_dx[3]" valueReference="45" description="Jacobian dF_tip/dx_tip, row-major 2x2, world frame: the force's change per tool displacement (for a plant's force_jacobian)" causality="output" variability="continuous">
      <Real unit="N/m" />
    </ScalarVariable>
    <ScalarVariable name="dF_dx[4]" valueReference="46" description="Jacobian dF_tip/dx_tip, row-major 2x2, world frame: the force's change per tool displacement (for a plant's force_jacobian)" causality="output" variability="continuous">
      <Real unit="N/m" />
    </ScalarVariable>
    <ScalarVariable name="dF_dv[1]" valueReference="47" description="Jacobian dF_tip/dv_tip, row-major 2x2, world frame: the force's change per tool velocity (for a plant's force_jacobian)" causality="output" variability="continuous">
      <Real unit="N.s/m" />
    </ScalarVariable>
    <ScalarVariable name="dF_dv[2]" valueReference="48" description="Jacobian dF_tip/dv_tip, row-major 2x2, world frame: the force's change per tool velocity (for a plant's force_jacobian)" causality="output" variability="continuous">
      <Real unit="N.s/m" />
    </ScalarVariable>
    <ScalarVariable name="dF_dv[3]" valueReference="49" description="Jacobian dF_tip/dv_tip, row-major 2x2, world frame: the force's change per tool velocity (for a plant's force_jacobian)" causality="output" variability="continuous">
      <Real unit="N.s/m" />
    </ScalarVariable>
    <ScalarVariable name="dF_dv[4]" valueReference="50" description="Jacobian dF_tip/dv_tip, row-major 2x2, world frame: the force's change per tool velocity (for a plant's force_jacobian)" causality="output" variability="continuous">
      <Real unit="N.s/m" />
    </ScalarVariable>
    <ScalarVariable name="t_x" valueReference="51" description="time of the tool state x_tip, v_tip (the plant's t_x)" causality="input" variability="discrete">
      <Real start="0.0" unit="s" />
    </ScalarVariable>
    <ScalarVariable name="t_s" valueReference="52" description="time of the tool state every other output is computed from: the input t_x (for a plant's force_jacobian and the trajectory's stamped inputs)" causality="output" variability="discrete">
      <Real unit="s" />
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="30" dependencies="26 27 28 29 52" />
      <Unknown index="31" dependencies="26 27 28 29 52" />
      <Unknown index="32" dependencies="26 27 28 29 52" />
      <Unknown index="33" dependencies="26 27 28 29 52" />
      <Unknown index="34" dependencies="26 27 28 29 52" />
      <Unknown index="35" dependencies="26 27 28 29 52" />
      <Unknown index="36" dependencies="26 27 28 29 52" />
      <Unknown index="37" dependencies="26 27 28 29 52" />
      <Unknown index="38" dependencies="26 27 28 29 52" />
      <Unknown index="39" dependencies="26 27 28 29 52" />
      <Unknown index="40" dependencies="26 27 28 29 52" />
      <Unknown index="41" dependencies="" />
      <Unknown index="42" dependencies="26 27 28 29 52" />
      <Unknown index="43" dependencies="26 27 28 29 52" />
      <Unknown index="44" dependencies="26 27 28 29 52" />
      <Unknown index="45" dependencies="26 27 28 29 52" />
      <Unknown index="46" dependencies="26 27 28 29 52" />
      <Unknown index="47" dependencies="26 27 28 29 52" />
      <Unknown index="48" dependencies="26 27 28 29 52" />
      <Unknown index="49" dependencies="26 27 28 29 52" />
      <Unknown index="50" dependencies="26 27 28 29 52" />
      <Unknown index="51" dependencies="26 27 28 29 52" />
      <Unknown index="53" dependencies="26 27 28 29 52" />
    </Outputs>
    <InitialUnknowns>
      <Unknown index="30" />
      <Unknown index="31" />
      <Unknown index="32" />
      <Unknown index="33" />
      <Unknown index="34" />
      <Unknown index="35" />
      <Unknown index="36" />
      <Unknown index="37" />
      <Unknown index="38" />
      <Unknown index="39" />
      <Unknown index="40" />
      <Unknown index="41" />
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
      <Unknown index="53" />
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
