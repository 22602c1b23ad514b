<?xml version="1.0" encoding="UTF-8"?>
<!-- Test net "straight": a 1 km straight two-way road along +x. Eastbound edge "east": 2 lanes of 3.5 m; westbound
     edge "west": 1 lane of 3.25 m. The tests know this geometry exactly (tests/vehicle_dyn/test_road_sensors.cpp). -->
<nodes>
    <node id="w" x="0" y="0" type="priority"/>
    <node id="e" x="1000" y="0" type="priority"/>
</nodes>
