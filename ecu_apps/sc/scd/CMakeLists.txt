# SCD (docs/adas-apps.md "SCD"): ATC and LKA as OSEK tasks on two vECUs, the LKA's mode forwarded by the ATC vECU
# in ATC_Status. Both images are SCB's application source built for one function each
# → build/firmware/sc_scd_ecu1.elf (ATC), build/firmware/sc_scd_ecu2.elf (LKA).
adas_add_osek_firmware(sc_scd_ecu1 OIL ecu1.oil SOURCES ../scb/app.c LIBRARIES adas_apps sc_frames
  DEFINES SC_WITH_ATC)
adas_add_osek_firmware(sc_scd_ecu2 OIL ecu2.oil SOURCES ../scb/app.c LIBRARIES adas_apps sc_frames
  DEFINES SC_WITH_LKA SC_LKA_MODE_FROM_STATUS)
