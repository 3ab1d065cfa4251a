<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Flags3"
  instantiationToken="{3f6c1f7a-2b1e-4f0c-9a51-0d6b8c2f7e33}" generationTool="deburr master tests"
  variableNamingConvention="structured">
  <CoSimulation modelIdentifier="Flags3" canHandleVariableCommunicationStepSize="true"/>
  <ModelVariables>
    <Float64 name="time" valueReference="100" causality="independent" variability="continuous"/>
    <Float64 name="mode" valueReference="0" causality="parameter" variability="fixed" start="0"/>
    <Float64 name="at" valueReference="1" causality="parameter" variability="fixed" start="0"/>
    <Float64 name="u" valueReference="2" causality="input" start="0"/>
    <Float32 name="u32" valueReference="3" causality="input" start="0"/>
    <Float64 name="y" valueReference="4" causality="output"/>
    <Float32 name="y32" valueReference="5" causality="output"/>
    <Float64 name="t" valueReference="6" causality="output"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="6" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
