<?xml version="1.0" encoding="UTF-8"?>
<!-- Test net "grade": a straight two-way road along +x rising from z = 0 at x = 0 to z = 15 m at x = 1000 m (1.5 %):
     netconvert keeps the nodes' z and interpolates the edges linearly. Eastbound edge "up", westbound "down", one
     lane of 3.5 m each (centres y = −1.75 and 1.75; lines at y = −3.5, 0, 3.5). tests/vehicle_dyn/test_road_elevation.cpp -->
<nodes>
    <node id="w" x="0" y="0" z="0" type="priority"/>
    <node id="e" x="1000" y="0" z="15" type="priority"/>
</nodes>
