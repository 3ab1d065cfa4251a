<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="NativeFault"
  guid="{8c4e810f-3df3-4a00-8276-176fa3c9f000}" generationTool="deburr fault tests"
  variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="NativeFault" canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true" canSerializeFMUstate="true">
    <SourceFiles>
      <File name="model.c"/>
      <File name="fmi2.c"/>
      <File name="params.c"/>
    </SourceFiles>
  </CoSimulation>
  <ModelVariables>
    <ScalarVariable name="fail_at" valueReference="0" causality="parameter" variability="fixed"
      initial="exact"><Real start="1e300"/></ScalarVariable>
    <ScalarVariable name="slow_at" valueReference="1" causality="parameter" variability="fixed"
      initial="exact"><Real start="1e300"/></ScalarVariable>
    <ScalarVariable name="slow_for" valueReference="2" causality="parameter" variability="fixed"
      initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="u" valueReference="3" causality="input" variability="continuous">
      <Real start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="4" causality="output" variability="continuous"
      initial="exact"><Real start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="5" dependencies=""/></Outputs>
  </ModelStructure>
</fmiModelDescription>
