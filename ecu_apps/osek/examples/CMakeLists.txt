# OSEK example applications.
adas_add_osek_firmware(osek_periodic3 OIL periodic3/app.oil SOURCES periodic3/app.c)
