<?xml version="1.0" encoding="UTF-8"?>
<!-- gain: y = k*u. Also packaged as once_only (TEST_FMU_ONCE_ONLY=true) and the bad_* variants. -->
<fmiModelDescription fmiVersion="2.0" modelName="gain" guid="{0ffd0691-e41f-5465-82d7-0df5e05f7a5a}"
    description="y = k*u, computed at the exit of initialisation and at the end of every step"
    generationTool="adas-cosim test FMU framework" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="gain" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUstate="true" canSerializeFMUstate="false"
      canBeInstantiatedOnlyOncePerProcess="false"/>
  <LogCategories>
    <Category name="logStatusWarning" description="warnings"/>
    <Category name="logStatusDiscard" description="steps that were discarded"/>
    <Category name="logStatusError" description="errors"/>
    <Category name="logStatusFatal" description="fatal errors"/>
    <Category name="logAll" description="debug messages (with loggingOn)"/>
  </LogCategories>
  <ModelVariables>
    <!-- 1 --> <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <!-- 2 --> <ScalarVariable name="y" valueReference="1" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <!-- 3 --> <ScalarVariable name="k" valueReference="2" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies="1"/></Outputs>
    <InitialUnknowns><Unknown index="2" dependencies="1 3"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
