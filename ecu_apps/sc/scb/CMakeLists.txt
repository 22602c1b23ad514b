# SCB (docs/adas-apps.md "SCB"): LKA and ATC as OSEK tasks on one vECU → build/firmware/sc_scb.elf.
adas_add_osek_firmware(sc_scb OIL app.oil SOURCES app.c LIBRARIES adas_apps sc_frames
  DEFINES SC_WITH_ATC SC_WITH_LKA)
