# OSEK example applications.
adas_add_osek_firmware(osek_periodic3 OIL periodic3/app.oil SOURCES periodic3/app.c)
# Its frame source: a bare-metal vECU that sends a CAN frame every 2 ms.
adas_add_firmware(osek_periodic3_sender SOURCES periodic3/sender.c LIBRARIES bsp)
