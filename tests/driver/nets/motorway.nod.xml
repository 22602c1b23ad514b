<?xml version="1.0" encoding="UTF-8"?>
<!-- Test net "motorway" of the driver's route mode (tests/driver/test_driver_route.cpp): 2 km straight east, a left
     curve of radius 1000 m over 30 degrees (524 m), then 1.5 km straight. -->
<nodes>
    <node id="m0" x="0" y="0" type="priority"/>
    <node id="m1" x="2000" y="0" type="priority"/>
    <node id="m2" x="2500.000" y="133.975" type="priority"/>
    <node id="m3" x="3799.038" y="883.975" type="priority"/>
</nodes>
