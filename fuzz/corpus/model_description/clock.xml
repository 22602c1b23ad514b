<?xml version="1.0" encoding="UTF-8"?>
<!-- clock: the FMU's own time as an output. -->
<fmiModelDescription fmiVersion="2.0" modelName="clock" guid="{31ea2407-7489-52f2-96a1-55c18ab993cb}"
    description="time = t + h after each step (the start time after initialisation)"
    generationTool="adas-cosim test FMU framework" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="clock" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUstate="true" canSerializeFMUstate="false"/>
  <LogCategories>
    <Category name="logStatusWarning" description="warnings"/>
    <Category name="logStatusDiscard" description="steps that were discarded"/>
    <Category name="logStatusError" description="errors"/>
    <Category name="logStatusFatal" description="fatal errors"/>
    <Category name="logAll" description="debug messages (with loggingOn)"/>
  </LogCategories>
  <ModelVariables>
    <!-- 1 --> <ScalarVariable name="time" valueReference="0" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="1" dependencies=""/></Outputs>
    <InitialUnknowns><Unknown index="1" dependencies=""/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
