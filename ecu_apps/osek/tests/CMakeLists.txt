# OSEK test firmware (tests/osek/test_osek_firmware.cpp): one folder per test with app.oil and app.c.
foreach(t preempt nonpreempt events resource alarms isr_nesting errors shutdown trace_known isr_resource internal ecc2)
  adas_add_osek_firmware(osek_${t} OIL ${t}/app.oil SOURCES ${t}/app.c)
endforeach()
